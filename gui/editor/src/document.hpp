#pragma once
// The editor's document: the scene and the plan settings, the single source of truth. Every edit
// is a command on the undo stack; after each one the document re-plans and re-animates, and
// emits changed() for the views to redraw.
#include <brachiate/brachiate.hpp>
#include <brachiate/scene_document.hpp>

#include <QObject>
#include <QUndoStack>
#include <atomic>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace brachiate::editor {

// Remembers solved swings by their exact input, so that an edit re-solves only the swings it
// changes (those before a dragged handhold keep their input bit for bit).
class SwingMemo : public SwingSolver {
 public:
  explicit SwingMemo(const SwingSolver& inner) : inner_(&inner) {}
  void set_inner(const SwingSolver& inner) { inner_ = &inner; }
  std::string name() const override { return inner_->name(); }
  SwingResult solve(const SwingInput& in) const override;
  void clear() { cache_.clear(); }
  std::size_t hits() const { return hits_; }
  // Remembers the swings `other` solved (with a solver of the same settings: the key holds the
  // swing's inputs, not the solver's), as if solved here; those already remembered are kept.
  void adopt(const SwingMemo& other);
  // Preview: a swing with a physics weight that is not remembered is solved key-based instead
  // (a drag shows it at once; the physics follows when the drag ends). Its index is recorded.
  void set_preview(bool on) { preview_ = on; }
  // The indices previewed since the last call, and forgets them.
  std::vector<std::size_t> take_previewed() { return std::exchange(previewed_, {}); }

 private:
  bool preview_ = false;
  mutable std::vector<std::size_t> previewed_;
  const SwingSolver* inner_;
  mutable std::vector<std::pair<std::string, SwingResult>> cache_;
  mutable std::size_t hits_ = 0;
};

// A document made ready to open off the GUI thread (Document::prepare): the file's document, its
// meshes, and the reach graph and clear plan the first re-plan would build, with the swings solved
// for them. Document::set_prepared then opens it without solving them again on the GUI thread.
struct PreparedDocument {
  SceneDocument doc;
  QString file;  // the name it goes by (may be empty)
  Geometry geometry;
  std::string geometry_error;
  std::shared_ptr<ReachGraph> graph;     // null when the scene lacks a start or a goal
  std::shared_ptr<const SwingMemo> memo;
  std::shared_ptr<const SwingSolver> solver;  // the memo's inner solver, kept alive with it
};

// Thrown by Document::prepare when its `cancel` flag is raised (between two swings it solves).
struct PrepareCancelled : std::exception {
  const char* what() const noexcept override { return "opening cancelled"; }
};

class Document : public QObject {
  Q_OBJECT
 public:
  explicit Document(QObject* parent = nullptr);
  ~Document() override;

  // Loading replaces the document only when the file is valid; throws brachiate::Error otherwise.
  // A scene file keeps the plan settings and camera bookmarks too (format version 2).
  void load(const QString& file);
  void save(const QString& file);  // atomic
  void set_scene(Scene scene);     // a new document (clears the undo stack)
  // A new document from a whole saved one; `file` is the name it goes by (may be empty).
  void set_document(SceneDocument d, const QString& file);
  // Safe on any thread: validates `d` (throws brachiate::Error), loads its meshes relative to
  // `file` (to the working folder when empty) and builds what its first re-plan needs, as
  // set_document would on the GUI thread. Throws PrepareCancelled once `cancel` is raised.
  static PreparedDocument prepare(SceneDocument d, const QString& file, const std::atomic<bool>* cancel = nullptr);
  // set_document(p.doc, p.file), taking p's meshes, graph and solved swings instead of making them.
  void set_prepared(PreparedDocument p);
  // The document as it would be saved.
  SceneDocument document() const { return {scene_, plan_settings_, editor_}; }

  const Scene& scene() const { return scene_; }
  const PlanResult& plan() const { return plan_; }
  const Animation& animation() const { return animation_; }
  bool has_animation() const { return !animation_.frames.empty(); }
  bool has_scene() const { return scene_.index_of(scene_.start) >= 0; }
  const PlanSettings& settings() const { return plan_settings_; }
  const EditorSettings& editor_settings() const { return editor_; }
  // The path animated by one solver alone (computed when first asked after a change): for the
  // editor's ghost of the other solver's pose.
  const Animation& pure_animation(bool physics);
  // The weight the swing is animated with: its own under the blend solver, 0 under the key-based
  // one, 1 under the physics one.
  double weight(std::size_t swing) const;
  double fps() const { return plan_settings_.fps; }
  const std::string& preset() const { return plan_settings_.physics_preset; }
  const std::string& solver() const { return plan_settings_.solver; }
  const PhysicsSettings& physics() const { return plan_settings_.physics; }
  void set_physics(const PhysicsSettings& p);  // springs and damping; undoable
  QUndoStack* undo_stack() { return &undo_; }
  bool modified() const { return !undo_.isClean(); }
  QString file() const { return file_; }
  void set_file(const QString& file) { file_ = file; }

  // Clear plans off the GUI thread (the main window turns it on; off, every round runs here):
  // after an edit of a scene with a mesh the document shows the path's first round at once (its
  // swings blocked by the mesh drawn as such) and the rounds that clear the mesh go on on a
  // worker; busy() meanwhile. When they come back (the scene and settings unchanged) the
  // document shows the clear path and emits changed() and settled(). A later edit supersedes them.
  void set_background(bool on) { background_ = on; }
  bool busy() const { return job_ != nullptr; }

  // While a drag is under way (interactive), swings whose physics is not solved yet for the new
  // input are shown key-based and marked previewed; ending it solves them (emits changed()).
  void set_interactive(bool on);
  bool interactive() const { return interactive_; }
  bool previewed(std::size_t swing) const;
  bool previewing() const { return !previewed_.empty(); }

  // Undoable edits. Each throws brachiate::Error (and changes nothing) for a value it refuses.
  // Moves with one `gesture` id (a drag) merge into one undo step; -1 never merges.
  void move_handhold(HandholdId id, const Vec3& to, int gesture = -1);
  // The handhold of h.id given h's position, radius, branch and direction (a move onto a branch);
  // merges with moves of the same gesture.
  void set_handhold(const Handhold& h, int gesture = -1);
  HandholdId add_handhold(const Vec3& at);
  void delete_handhold(HandholdId id);
  void set_weights(const std::vector<std::size_t>& swings, double weight);  // weight in [0, 1]
  void set_start_goal(HandholdId start, HandholdId goal);
  void set_fps(double fps);
  void set_solver(const std::string& solver);  // "keyframe", "physics" or "blend"
  void set_gibbon(const GibbonParams& g);             // validated first; throws SceneError
  void generate(const SamplingParams& p, int attempts = 20);  // stratified sampling, undoable
  void replace_scene(Scene scene, const QString& what);      // undoable (a generated forest)
  void set_preset(const std::string& preset);  // resets the physics settings to the preset's
  void set_cameras(std::vector<CameraBookmark> cameras, const QString& what);
  // ---- flight (issue 14): gaits. The planner's (continuous: swings only; auto: flight edges up
  // to gibbon.leap_limit, flown beyond two reaches; ricochetal: every swing flies) and each
  // swing's own as the artist sets it (Auto: the planner's choice). Undoable, saved with the scene.
  void set_plan_gait(Gait gait);
  void set_gaits(const std::vector<std::size_t>& swings, Gait gait);
  Gait plan_gait() const { return plan_settings_.gait; }
  // The gait swing `swing` is animated with (Continuous for a swing the animation has not).
  Gait gait(std::size_t swing) const;
  // ---- end flight

  // The scene's meshes (scene.geometry), loaded relative to the document's file (to the working
  // folder while it has none): the view draws them and the reach graph's swings must clear them.
  // Empty when there are none or they failed to load (geometry_error() says why).
  const Geometry& geometry() const { return geometry_; }
  const std::string& geometry_error() const { return geometry_error_; }
  // The swings the geometry blocks in the reach graph of the last plan: by the graph's model path,
  // and (BlockedSwing::by_solver) those the document's solver was seen to take through the mesh.
  // With a mesh the document's plan is a clear plan (clear_plan.hpp): after each plan that is not
  // a drag's preview it animates the path, blocks each swing whose body meets the mesh and plans
  // again, so the path it shows keeps the body clear as its solver animates it. The blocks stay
  // while the solver's settings and the two holds do.
  std::vector<BlockedSwing> blocked_swings() const;
  // A reach graph of `scene` built on another thread (Handholds from Geometry builds the new
  // scene's, and its clear plan, beside the placement): the next re-plan takes it instead of
  // building its own when the document's scene is then exactly `scene` on the same mesh.
  // With `memo`, the swings that thread solved for the clear plan (through a SwingMemo of a
  // make_solver() made with `settings`) are taken too, when the settings are still those: the
  // re-plan's animation then solves none of them again on the GUI thread.
  void offer_graph(const Scene& scene, std::shared_ptr<ReachGraph> graph,
                   std::shared_ptr<const SwingMemo> memo = nullptr, const PlanSettings& settings = {});
  // Swings the document's animation took from its memo rather than solving them (tests).
  std::size_t memo_hits() const { return memo_ ? memo_->hits() : 0; }
  // What that thread needs to build the graph and its clear plan as the document would: the
  // obstacles of `scene` against geometry() (none without a mesh), the solver and its options.
  std::optional<SwingObstacles> obstacles_for(const Scene& scene) const;
  std::unique_ptr<BlendSolver> make_solver() const { return make_solver(plan_settings_); }
  AnimateOptions animate_options() const { return animate_options(plan_settings_); }
  static std::unique_ptr<BlendSolver> make_solver(const PlanSettings& p);
  static AnimateOptions animate_options(const PlanSettings& p);
  // The reach graph the document plans on for `scene` under `p` (flight edges unless the gait is
  // continuous), with `obstacles` when the scene has a mesh.
  static std::unique_ptr<ReachGraph> make_graph(const Scene& scene, const PlanSettings& p,
                                                std::optional<SwingObstacles> obstacles);
  // Adds the mesh in `file` to the scene, undoable: referenced relative to the document's folder
  // when it has a file, else by its absolute path. Throws brachiate::Error (nothing changed) for
  // a mesh that does not load.
  void import_geometry(const QString& file);
  // The branches of geometry() (its skeleton, found once per mesh: Handholds from Geometry and
  // branch snapping share it). Not undoable state: a function of the mesh, forgotten with it.
  bool branches_known() const { return branches_known_; }
  const std::vector<Branch>& branches() const { return branches_; }
  // Kept only when `of` is still geometry() (a search that outlived its mesh is dropped).
  void set_branches(std::vector<Branch> branches, const Geometry& of);

  // Called before each edit goes on the undo stack (after it was checked): the Python console
  // opens its undo step there, so code whose edits were all refused leaves no empty step.
  void set_before_push(std::function<void()> f) { before_push_ = std::move(f); }

  // Applied by the commands (not undoable by themselves).
  void apply_scene(const Scene& scene);
  void apply_settings(const PlanSettings& p);
  void apply_editor(const EditorSettings& e);

 signals:
  void changed();
  void cameras_changed();
  void settled();  // a background clear plan came back (or was dropped: busy() is false again)

 private:
  void recompute();
  void replan();
  void refresh_geometry();
  void reset_document(SceneDocument d, const QString& file);  // set_document without re-planning
  std::filesystem::path scene_path() const;  // what the meshes' relative paths are relative to
  static std::filesystem::path scene_path(const QString& file);
  Geometry geometry_;
  std::vector<GeometryReference> geometry_refs_;  // what geometry_ was loaded from
  std::filesystem::path geometry_base_;
  std::string geometry_error_;
  std::vector<Branch> branches_;
  bool branches_known_ = false;
  void ensure_solver();
  // The reach graph and re-planner kept across edits: an edit that moved one handhold (each step
  // of a drag) moves it in the graph and re-plans through it, two short searches, instead of
  // building the graph of the whole scene again and searching all of it.
  std::unique_ptr<ReachGraph> graph_;
  std::unique_ptr<Replanner> replanner_;
  std::optional<HandholdId> moved_;  // the one handhold the last applied scene moved
  std::shared_ptr<ReachGraph> offered_graph_;
  std::shared_ptr<const SwingMemo> offered_memo_;
  PlanSettings offered_settings_;
  Scene offered_scene_;
  const void* offered_mesh_ = nullptr;
  PlanSettings vetoes_for_;  // the settings the solver's blocks in graph_ were found with
  void clear_path();          // the clear plan's rounds on graph_ (see blocked_swings())
  // ---- background clear plans (set_background)
  struct ClearJob;
  std::shared_ptr<ClearJob> job_;
  bool background_ = false;
  bool adopting_ = false;  // the re-plan taking a job's graph: its rounds, if any are left, run here
  void start_clear_job();
  void drop_clear_job();
  // ---- end background
  void push_settings(PlanSettings after, const QString& what);
  void push(QUndoCommand* c);
  std::function<void()> before_push_;
  std::vector<std::size_t> previewed_;
  bool interactive_ = false;
  Scene scene_;
  PlanResult plan_;
  Animation animation_;
  Animation pure_[2];
  bool pure_ok_[2] = {false, false};
  PlanSettings plan_settings_;
  EditorSettings editor_;
  std::unique_ptr<BlendSolver> solver_;
  std::unique_ptr<SwingMemo> memo_;
  GibbonParams memo_rig_;
  QUndoStack undo_;
  QString file_;
};

}  // namespace brachiate::editor
