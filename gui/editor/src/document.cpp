#include "document.hpp"

#include <QFutureWatcher>
#include <QUndoCommand>
#include <QtConcurrent/QtConcurrentRun>
#include <algorithm>
#include <cmath>

namespace brachiate::editor {

namespace {

// Scene edits store the scene before and after: plain values, exact undo.
class SceneCommand : public QUndoCommand {
 public:
  SceneCommand(Document* doc, Scene before, Scene after, const QString& text, int merge_id = -1)
      : QUndoCommand(text), doc_(doc), before_(std::move(before)), after_(std::move(after)), merge_id_(merge_id) {}
  void undo() override { doc_->apply_scene(before_); }
  void redo() override { doc_->apply_scene(after_); }
  int id() const override { return merge_id_; }
  bool mergeWith(const QUndoCommand* other) override {
    // A drag is many moves of one handhold; they undo as one.
    auto* o = static_cast<const SceneCommand*>(other);
    if (o->merge_id_ != merge_id_ || merge_id_ < 0) return false;
    after_ = o->after_;
    return true;
  }

 private:
  Document* doc_;
  Scene before_, after_;
  int merge_id_;
};

// Plan settings (weights, solver, frame rate, physics) before and after: one command for all.
class SettingsCommand : public QUndoCommand {
 public:
  SettingsCommand(Document* doc, PlanSettings before, PlanSettings after, const QString& text)
      : QUndoCommand(text), doc_(doc), before_(std::move(before)), after_(std::move(after)) {}
  void undo() override { doc_->apply_settings(before_); }
  void redo() override { doc_->apply_settings(after_); }

 private:
  Document* doc_;
  PlanSettings before_, after_;
};

class EditorCommand : public QUndoCommand {
 public:
  EditorCommand(Document* doc, EditorSettings before, EditorSettings after, const QString& text)
      : QUndoCommand(text), doc_(doc), before_(std::move(before)), after_(std::move(after)) {}
  void undo() override { doc_->apply_editor(before_); }
  void redo() override { doc_->apply_editor(after_); }

 private:
  Document* doc_;
  EditorSettings before_, after_;
};

constexpr int kDragMerge = 1000;

}  // namespace

SwingResult SwingMemo::solve(const SwingInput& in) const {
  // The key: every input the solvers read, as raw bytes (exact equality, no tolerance). The
  // solvers read the scene only through the swing's two holds and its world settings.
  std::string key;
  auto put = [&key](const auto& v) { key.append(reinterpret_cast<const char*>(&v), sizeof v); };
  auto put_hold = [&](const Handhold& h) {
    put(h.id);
    put(h.position);
    put(h.radius);
    put(h.direction.has_value());
    if (h.direction) put(*h.direction);
    put(h.compliance.has_value());
    if (h.compliance) {
      put(h.compliance->stiffness);
      put(h.compliance->damping_ratio);
      put(h.compliance->mass);
    }
  };
  put_hold(in.scene->handhold(in.swing.from));
  put_hold(in.scene->handhold(in.swing.to));
  put(in.swing.index);
  put(in.swing.leading);
  put(in.swing.weight);
  put(in.swing.gait);
  const SwingState& s = in.incoming;
  put(s.body);
  put(s.body_velocity);
  put(s.orientation);
  put(s.angular_velocity);
  put(s.torso_lean);
  for (const HandState& h : s.hands) {
    put(h.position);
    put(h.hold);
    put(h.exact);
    put(h.swing_velocity);  // --- released arm carried on (issue 14) --- end
  }
  put(s.chest);
  put(s.caught);
  put(in.sample_rate);
  put(in.first_sample);
  put(in.scene->world.gravity);
  put(in.scene->world.branches);
  // The free elbow's memory carries over from the pose before.
  put(in.previous_pose != nullptr);
  if (in.previous_pose) {
    put(in.previous_time);
    for (const Vec3& p : in.previous_pose->position) put(p);
    for (const Quat& q : in.previous_pose->rotation) put(q);
    put(in.previous_pose->contact);
    put(in.previous_pose->hold);
  }
  // Least recently used first: a hit moves to the back, so the swings of the path last animated
  // outlive the 200 the cap drops (a clear plan's many rounds solve hundreds of swings).
  for (auto it = cache_.begin(); it != cache_.end(); ++it)
    if (it->first == key) {
      ++hits_;
      std::rotate(it, it + 1, cache_.end());
      return cache_.back().second;
    }
  if (preview_ && in.swing.weight > 0.0) {
    SwingInput key_based = in;
    key_based.swing.weight = 0.0;
    previewed_.push_back(in.swing.index);
    return solve(key_based);  // remembered under its own (weight 0) key
  }
  SwingResult r = inner_->solve(in);
  if (cache_.size() > 400) cache_.erase(cache_.begin(), cache_.begin() + 200);
  cache_.emplace_back(std::move(key), r);
  return r;
}

Document::Document(QObject* parent) : QObject(parent) {}

// A clear plan's rounds on a worker: copies of everything it reads (the scene, the graph with the
// blocks so far, the swings solved so far, its own solver), so the GUI thread's edits never race it.
struct Document::ClearJob {
  Scene scene;
  PlanSettings settings;
  const void* mesh = nullptr;
  std::shared_ptr<ReachGraph> graph;
  std::shared_ptr<SwingMemo> memo;
  std::shared_ptr<const SwingSolver> solver;
  std::atomic<bool> cancel{false};
  std::unique_ptr<QFutureWatcher<void>> watcher;
};

Document::~Document() { drop_clear_job(); }

void Document::drop_clear_job() {
  if (!job_) return;
  job_->cancel = true;  // the worker stops before its next swing; its result is not taken
  job_->watcher.reset();  // (never inside its own signal: the finish lets go of job_ first)
  job_.reset();
}

void Document::set_scene(Scene scene) {
  SceneDocument d;
  d.scene = std::move(scene);
  set_document(std::move(d), QString());
}

void Document::reset_document(SceneDocument d, const QString& file) {
  undo_.clear();
  scene_ = std::move(d.scene);
  plan_settings_ = std::move(d.plan);
  editor_ = std::move(d.editor);
  editor_.unsaved_edits_of.clear();
  file_ = file;
  moved_.reset();
}

void Document::set_document(SceneDocument d, const QString& file) {
  validate(d.scene);
  validate(d.plan);
  reset_document(std::move(d), file);
  recompute();
  emit cameras_changed();
}

namespace {
// The worker's swings, solved through the document's kind of memo; raising `cancel` stops it
// between two swings (the clear plan's rounds have no other place to stop).
class CancellableSolver : public SwingSolver {
 public:
  CancellableSolver(const SwingSolver& inner, const std::atomic<bool>* cancel) : inner_(inner), cancel_(cancel) {}
  std::string name() const override { return inner_.name(); }
  SwingResult solve(const SwingInput& in) const override {
    if (cancel_ && cancel_->load()) throw PrepareCancelled();
    return inner_.solve(in);
  }

 private:
  const SwingSolver& inner_;
  const std::atomic<bool>* cancel_;
};

// The clear plan's rounds off the GUI thread, through `memo` (on its own solver `solver` again
// when they end): up to 1000 rounds, past a re-plan's 64; raising `cancel` stops them between
// two swings. What is wrong with a scene the document's own re-plan says.
void clear_rounds(ReachGraph& graph, const Scene& scene, const Geometry& mesh, SwingMemo& memo,
                  const SwingSolver& solver, const PlanSettings& settings, const std::atomic<bool>* cancel) {
  const CancellableSolver stoppable(solver, cancel);
  memo.set_inner(stoppable);
  ClearPlanOptions c;
  c.animate = Document::animate_options(settings);
  c.max_rounds = 1000;
  try {
    (void)clear_plan(graph, scene, scene.start, scene.goal, mesh, memo, c);
  } catch (const std::exception&) {
  }
  memo.set_inner(solver);  // the memo outlives `stoppable`
}
}  // namespace

PreparedDocument Document::prepare(SceneDocument d, const QString& file, const std::atomic<bool>* cancel) {
  validate(d.scene);
  validate(d.plan);
  PreparedDocument p;
  p.file = file;
  try {
    p.geometry = load_scene_geometry(d.scene, scene_path(file));
  } catch (const std::exception& e) {
    p.geometry_error = e.what();  // the document's own message for a mesh that does not load
  }
  const Scene& s = d.scene;
  if (cancel && cancel->load()) throw PrepareCancelled();
  if (s.index_of(s.start) >= 0 && s.index_of(s.goal) >= 0) {
    std::optional<SwingObstacles> obstacles;
    if (!p.geometry.empty()) obstacles = SwingObstacles::for_scene(s, p.geometry);
    std::shared_ptr<ReachGraph> graph = make_graph(s, d.plan, std::move(obstacles));
    const std::shared_ptr<const BlendSolver> solver = make_solver(d.plan);
    auto memo = std::make_shared<SwingMemo>(*solver);
    clear_rounds(*graph, s, p.geometry, *memo, *solver, d.plan, cancel);
    // animate() turns a solver's exception into a failed swing: the flag is read again here.
    if (cancel && cancel->load()) throw PrepareCancelled();
    p.graph = std::move(graph);
    p.memo = std::move(memo);
    p.solver = solver;
  }
  p.doc = std::move(d);
  return p;
}

void Document::set_prepared(PreparedDocument p) {
  reset_document(std::move(p.doc), p.file);
  // The meshes as refresh_geometry() would load them for this file.
  geometry_refs_ = scene_.geometry;
  geometry_base_ = scene_path().parent_path() / "scene.json";
  geometry_ = std::move(p.geometry);
  geometry_error_ = std::move(p.geometry_error);
  branches_.clear();
  branches_known_ = false;
  graph_.reset();
  if (p.graph) offer_graph(scene_, std::move(p.graph), std::move(p.memo), plan_settings_);
  recompute();
  emit cameras_changed();
}

void Document::load(const QString& file) {
  SceneDocument d = load_scene_document(file.toStdString());  // throws; nothing changed then
  set_document(std::move(d), file);
  undo_.setClean();
}

void Document::save(const QString& file) {
  // Mesh references relative to the old folder are made relative to the new one.
  const std::filesystem::path from = scene_path().parent_path(), to = std::filesystem::absolute(file.toStdString()).parent_path();
  if (from != to) {
    bool any = false;
    for (GeometryReference& g : scene_.geometry) {
      const std::filesystem::path p(g.path);
      if (p.is_absolute()) continue;
      g.path = std::filesystem::proximate(from / p, to).generic_string();
      any = true;
    }
    if (any) geometry_refs_ = scene_.geometry, geometry_base_ = to / "scene.json";  // the same meshes
  }
  save_scene_document(document(), file.toStdString());
  file_ = file;
  undo_.setClean();
}

namespace {
// The handhold `after` moved, when that is the only change from `before` the graph can see.
std::optional<HandholdId> single_move(const Scene& before, const Scene& after) {
  if (before.handholds.size() != after.handholds.size() || before.start != after.start || before.goal != after.goal ||
      before.gibbon != after.gibbon)
    return std::nullopt;
  std::optional<HandholdId> moved;
  for (std::size_t i = 0; i < after.handholds.size(); ++i) {
    const Handhold &a = before.handholds[i], &b = after.handholds[i];
    if (a.id != b.id) return std::nullopt;
    // The graph's edges and costs are the positions' alone: a hold moved onto another branch
    // (a new radius, branch and direction) is still one move.
    if (a.position != b.position || a.radius != b.radius || a.branch != b.branch || a.direction != b.direction) {
      if (moved) return std::nullopt;
      moved = b.id;
    }
  }
  return moved;
}
}  // namespace

void Document::apply_scene(const Scene& scene) {
  moved_ = scene.geometry == scene_.geometry ? single_move(scene_, scene) : std::nullopt;
  scene_ = scene;
  recompute();
}

std::filesystem::path Document::scene_path(const QString& file) {
  if (file.isEmpty()) return std::filesystem::current_path() / "untitled.json";
  return std::filesystem::absolute(file.toStdString());
}

std::filesystem::path Document::scene_path() const { return scene_path(file_); }

void Document::refresh_geometry() {
  const std::filesystem::path base = scene_path().parent_path();
  if (scene_.geometry == geometry_refs_ && base == geometry_base_.parent_path()) return;
  geometry_refs_ = scene_.geometry;
  geometry_base_ = base / "scene.json";
  geometry_error_.clear();
  branches_.clear();
  branches_known_ = false;
  graph_.reset();  // the swings are tested anew
  try {
    geometry_ = load_scene_geometry(scene_, scene_path());
  } catch (const std::exception& e) {
    geometry_ = Geometry();
    geometry_error_ = e.what();
  }
}

std::vector<BlockedSwing> Document::blocked_swings() const {
  return graph_ ? graph_->blocked_swings() : std::vector<BlockedSwing>{};
}

void Document::import_geometry(const QString& file) {
  const std::filesystem::path f = std::filesystem::absolute(file.toStdString());
  (void)Geometry::load(f);  // throws, naming the file and the problem; nothing changed
  GeometryReference ref;
  ref.path = file_.isEmpty() ? f.generic_string() : std::filesystem::proximate(f, scene_path().parent_path()).generic_string();
  Scene after = scene_;
  after.geometry.push_back(ref);
  validate(after);
  push(new SceneCommand(this, scene_, after, "Import geometry " + QString::fromStdString(f.filename().string())));
}

void Document::set_branches(std::vector<Branch> branches, const Geometry& of) {
  if (&of.vertices() != &geometry_.vertices() || geometry_.empty()) return;
  branches_ = std::move(branches);
  branches_known_ = true;
}

std::optional<SwingObstacles> Document::obstacles_for(const Scene& scene) const {
  if (geometry_.empty()) return std::nullopt;
  return SwingObstacles::for_scene(scene, geometry_);
}

void SwingMemo::adopt(const SwingMemo& other) {
  for (const auto& entry : other.cache_)
    if (std::none_of(cache_.begin(), cache_.end(), [&](const auto& e) { return e.first == entry.first; }))
      cache_.push_back(entry);
  if (cache_.size() > 400) cache_.erase(cache_.begin(), cache_.end() - 400);
}

void Document::offer_graph(const Scene& scene, std::shared_ptr<ReachGraph> graph, std::shared_ptr<const SwingMemo> memo,
                           const PlanSettings& settings) {
  offered_scene_ = scene;
  offered_graph_ = std::move(graph);
  offered_memo_ = std::move(memo);
  offered_settings_ = settings;
  offered_mesh_ = &geometry_.vertices();
}

void Document::replan() {
  refresh_geometry();
  if (moved_ && graph_ && replanner_) {
    graph_->move(*moved_, scene_.handhold(*moved_).position);
    plan_ = replanner_->replan(*graph_, *moved_);
  } else {
    validate(scene_);
    std::optional<SwingObstacles> obstacles = obstacles_for(scene_);
    if (offered_graph_ && offered_mesh_ == &geometry_.vertices() && offered_scene_ == scene_) {
      graph_ = std::make_unique<ReachGraph>(std::move(*offered_graph_));  // built on the worker
      if (offered_memo_ && offered_settings_ == plan_settings_) {
        ensure_solver();
        memo_->adopt(*offered_memo_);  // and the swings of its clear plan solved there
      }
    } else {
      // The solver's blocks of the graph before carry over while its settings and both holds stay.
      if (obstacles && graph_ && graph_->obstacles() && vetoes_for_ == plan_settings_)
        for (const auto& [pair, why] : graph_->obstacles()->vetoed) {
          const std::ptrdiff_t ia = scene_.index_of(pair.first), ib = scene_.index_of(pair.second);
          if (ia < 0 || ib < 0 || graph_->index_of(pair.first) < 0 || graph_->index_of(pair.second) < 0) continue;
          if (scene_.handholds[static_cast<std::size_t>(ia)].position == graph_->handhold(pair.first).position &&
              scene_.handholds[static_cast<std::size_t>(ib)].position == graph_->handhold(pair.second).position)
            obstacles->vetoed.emplace(pair, why);
        }
      graph_ = make_graph(scene_, plan_settings_, std::move(obstacles));
    }
    offered_graph_.reset();
    offered_memo_.reset();
    replanner_ = std::make_unique<Replanner>(scene_.start, scene_.goal);
    plan_ = replanner_->plan(*graph_);
  }
  vetoes_for_ = plan_settings_;
  moved_.reset();
}

std::unique_ptr<ReachGraph> Document::make_graph(const Scene& scene, const PlanSettings& p,
                                                 std::optional<SwingObstacles> obstacles) {
  // ---- flight (issue 14): flight edges up to the leap limit unless the gait is continuous.
  std::optional<Flights> flights;
  if (p.gait != Gait::Continuous) flights = scene_flights(scene);
  return std::make_unique<ReachGraph>(scene, std::nullopt, CostModel{}, std::move(obstacles), std::move(flights));
  // ---- end flight
}

std::unique_ptr<BlendSolver> Document::make_solver(const PlanSettings& p) {
  return std::make_unique<BlendSolver>(KeyframeSolver{p.keyframe}, PhysicsSolver{p.physics});
}

AnimateOptions Document::animate_options(const PlanSettings& p) {
  // The key-based and physics solvers are the blend at weight 0 and 1, bit for bit.
  AnimateOptions o;
  o.fps = p.fps;
  if (p.solver == "blend") {
    o.weights = p.weights;
    o.default_weight = p.default_weight;
  } else {
    o.default_weight = p.solver == "physics" ? 1.0 : 0.0;
  }
  // ---- flight (issue 14): the artist's gaits; Auto (and swings without one) the planner's: with
  // auto the gap decides (a flight edge is a gap beyond two reaches), with ricochetal all fly.
  const Gait planner = p.gait;
  o.default_gait = planner == Gait::Ricochetal ? Gait::Ricochetal : planner == Gait::Auto ? Gait::Auto : Gait::Continuous;
  for (Gait g : p.gaits) o.gaits.push_back(g == Gait::Auto ? o.default_gait : g);
  // ---- end flight
  return o;
}

void Document::clear_path() {
  drop_clear_job();  // an edit's re-plan supersedes the rounds of the one before
  const AnimateOptions o = animate_options();
  for (int round = 1;; ++round) {
    animation_ = animate(scene_, *plan_.path, *memo_, o);
    previewed_ = memo_->take_previewed();
    if (geometry_.empty() || interactive_ || round >= 64) return;
    const MeshClearanceReport report = mesh_clearance(animation_, geometry_);
    const std::vector<BlockedSwing> blocks =
        swings_meeting_mesh(*plan_.path, animation_, report, geometry_, memo_->name());
    if (blocks.empty()) return;
    // The first round is shown; the rest (tens of rounds of swings solved: seconds on a forest)
    // go on on a worker.
    if (background_ && !adopting_ && round == 1) return start_clear_job();
    for (const BlockedSwing& b : blocks) graph_->block(b);
    plan_ = replanner_->plan(*graph_);
    if (!plan_.ok()) {
      plan_.no_path.mesh = geometry_.source();
      animation_ = Animation{};
      return;
    }
  }
}

void Document::start_clear_job() {
  auto job = std::make_shared<ClearJob>();
  job->scene = scene_;
  job->settings = plan_settings_;
  job->mesh = &geometry_.vertices();
  job->graph = std::make_shared<ReachGraph>(*graph_);  // with the blocks found so far
  job->solver = make_solver(plan_settings_);
  job->memo = std::make_shared<SwingMemo>(*memo_);   // and the swings solved so far
  job->memo->set_preview(false);
  job->memo->take_previewed();
  job->watcher = std::make_unique<QFutureWatcher<void>>();
  job_ = job;
  connect(job->watcher.get(), &QFutureWatcher<void>::finished, this, [this, job] {
    if (job_ != job) return;  // superseded: dropped meanwhile
    job->watcher.release()->deleteLater();
    job_.reset();
    if (scene_ == job->scene && plan_settings_ == job->settings && job->mesh == &geometry_.vertices()) {
      offer_graph(scene_, job->graph, job->memo, job->settings);
      adopting_ = true;
      recompute();  // takes the graph and its swings: the clear path, nothing solved here
      adopting_ = false;
    }
    emit settled();
  });
  const Geometry mesh = geometry_;  // copies share the mesh and its (thread-safe) tree
  job->watcher->setFuture(QtConcurrent::run([job, mesh] {
    clear_rounds(*job->graph, job->scene, mesh, *job->memo, *job->solver, job->settings, &job->cancel);
  }));
}

void Document::apply_settings(const PlanSettings& p) {
  plan_settings_ = p;
  recompute();
}

void Document::apply_editor(const EditorSettings& e) {
  editor_ = e;
  emit cameras_changed();
}

double Document::weight(std::size_t swing) const {
  const PlanSettings& p = plan_settings_;
  if (p.solver == "keyframe") return 0.0;
  if (p.solver == "physics") return 1.0;
  return swing < p.weights.size() ? p.weights[swing] : p.default_weight;
}

void Document::push(QUndoCommand* c) {
  if (before_push_) before_push_();
  undo_.push(c);
}

void Document::push_settings(PlanSettings after, const QString& what) {
  validate(after, "settings");  // throws InvalidArgument, nothing changed
  if (after == plan_settings_) return;
  push(new SettingsCommand(this, plan_settings_, std::move(after), what));
}

void Document::set_physics(const PhysicsSettings& p) {
  PlanSettings after = plan_settings_;
  after.physics = p;
  push_settings(std::move(after), "Change physics settings");
}

void Document::set_cameras(std::vector<CameraBookmark> cameras, const QString& what) {
  EditorSettings after = editor_;
  after.cameras = std::move(cameras);
  push(new EditorCommand(this, editor_, std::move(after), what));
}

const Animation& Document::pure_animation(bool physics) {
  const int i = physics ? 1 : 0;
  if (!pure_ok_[i]) {
    pure_[i] = Animation{};
    if (plan_.ok()) {
      // Through the memo: weight 1 is the physics bit for bit, weight 0 the key-based solver,
      // and swings a drag did not change are not solved again.
      ensure_solver();
      AnimateOptions o;
      o.fps = plan_settings_.fps;
      o.default_weight = physics ? 1.0 : 0.0;
      const AnimateOptions planned = animate_options();  // flight (issue 14): the same gaits
      o.gaits = planned.gaits;
      o.default_gait = planned.default_gait;
      pure_[i] = animate(scene_, *plan_.path, *memo_, o);
      memo_->take_previewed();  // the ghosts' previews are not the document's
    }
    pure_ok_[i] = true;
  }
  return pure_[i];
}

void Document::ensure_solver() {
  // Same solver settings: keep the memo (unchanged swings are not solved again).
  const PlanSettings& p = plan_settings_;
  if (!solver_ || !(solver_->physics().settings() == p.physics) || !(solver_->keyframe().settings() == p.keyframe) ||
      memo_rig_ != scene_.gibbon) {
    solver_ = std::make_unique<BlendSolver>(KeyframeSolver{p.keyframe}, PhysicsSolver{p.physics});
    memo_ = std::make_unique<SwingMemo>(*solver_);
    memo_rig_ = scene_.gibbon;
  }
  memo_->set_preview(interactive_);
}

void Document::set_interactive(bool on) {
  interactive_ = on;
  if (memo_) memo_->set_preview(on);
  if (!on && !previewed_.empty()) return recompute();  // the physics the drag put off
  if (!on && !geometry_.empty() && plan_.ok() && graph_ && replanner_) {
    // The clear plan's rounds the drag put off (its steps only previewed the path).
    ensure_solver();
    clear_path();
    emit changed();
  }
}

bool Document::previewed(std::size_t swing) const {
  return std::find(previewed_.begin(), previewed_.end(), swing) != previewed_.end();
}

void Document::recompute() {
  drop_clear_job();
  pure_ok_[0] = pure_ok_[1] = false;
  plan_ = PlanResult{};
  animation_ = Animation{};
  previewed_.clear();
  if (scene_.index_of(scene_.start) < 0 || scene_.index_of(scene_.goal) < 0) {
    graph_.reset();  // built anew for the next scene that has both
    moved_.reset();
    emit changed();
    return;
  }
  replan();
  if (plan_.ok()) {
    ensure_solver();
    clear_path();
  }
  emit changed();
}

void Document::move_handhold(HandholdId id, const Vec3& to, int gesture) {
  Scene after = scene_;
  const auto i = after.index_of(id);
  if (i < 0) throw InvalidArgument("move: no handhold has id " + std::to_string(id));
  after.handholds[static_cast<std::size_t>(i)].position = to;
  after.path.reset();
  push(new SceneCommand(this, scene_, after, QString("Move handhold %1").arg(id), gesture < 0 ? -1 : kDragMerge + gesture % 100000));
}

void Document::set_handhold(const Handhold& h, int gesture) {
  Scene after = scene_;
  const auto i = after.index_of(h.id);
  if (i < 0) throw InvalidArgument("move: no handhold has id " + std::to_string(h.id));
  after.handholds[static_cast<std::size_t>(i)] = h;
  after.path.reset();
  validate(after);
  push(new SceneCommand(this, scene_, after, QString("Move handhold %1").arg(h.id), gesture < 0 ? -1 : kDragMerge + gesture % 100000));
}

HandholdId Document::add_handhold(const Vec3& at) {
  Scene after = scene_;
  HandholdId id = 0;
  for (const Handhold& h : after.handholds) id = std::max(id, h.id + 1);
  after.handholds.push_back(Handhold{id, at, 0.03, std::nullopt});
  after.path.reset();
  push(new SceneCommand(this, scene_, after, QString("Add handhold %1").arg(id)));
  return id;
}

void Document::delete_handhold(HandholdId id) {
  if (id == scene_.start || id == scene_.goal)
    throw InvalidArgument("handhold " + std::to_string(id) + " is the start or the goal; pick another first");
  Scene after = scene_;
  const auto i = after.index_of(id);
  if (i < 0) throw InvalidArgument("delete: no handhold has id " + std::to_string(id));
  after.handholds.erase(after.handholds.begin() + i);
  after.path.reset();
  push(new SceneCommand(this, scene_, after, QString("Delete handhold %1").arg(id)));
}

void Document::set_weights(const std::vector<std::size_t>& swings, double weight) {
  if (!(weight >= 0.0 && weight <= 1.0))
    throw InvalidArgument("weight " + QString::number(weight).toStdString() +
                          " is outside [0, 1]: 0 is key-based, 1 physics, between them a blend");
  PlanSettings after = plan_settings_;
  const std::size_t n = animation_.swings.size();
  if (after.weights.size() < n) after.weights.resize(n, after.default_weight);
  for (std::size_t s : swings) {
    if (s >= after.weights.size())
      throw InvalidArgument("swing " + std::to_string(s) + " does not exist; the path has " + std::to_string(n) + " swings");
    after.weights[s] = weight;
  }
  push_settings(std::move(after), "Set blend weight");
}

// ---- flight (issue 14)
void Document::set_plan_gait(Gait gait) {
  PlanSettings after = plan_settings_;
  after.gait = gait;
  push_settings(std::move(after), QString("Plan with the %1 gait").arg(gait_name(gait)));
}

void Document::set_gaits(const std::vector<std::size_t>& swings, Gait gait) {
  PlanSettings after = plan_settings_;
  const std::size_t n = animation_.swings.size();
  if (after.gaits.size() < n) after.gaits.resize(n, Gait::Auto);
  for (std::size_t s : swings) {
    if (s >= after.gaits.size())
      throw InvalidArgument("swing " + std::to_string(s) + " does not exist; the path has " + std::to_string(n) + " swings");
    after.gaits[s] = gait;
  }
  push_settings(std::move(after), QString("Set gait %1").arg(gait_name(gait)));
}

Gait Document::gait(std::size_t swing) const {
  return swing < animation_.swings.size() ? animation_.swings[swing].swing.gait : Gait::Continuous;
}
// ---- end flight

void Document::set_start_goal(HandholdId start, HandholdId goal) {
  Scene after = scene_;
  after.start = start;
  after.goal = goal;
  after.path.reset();
  validate(after);
  push(new SceneCommand(this, scene_, after, "Set start and goal"));
}

void Document::set_gibbon(const GibbonParams& g) {
  Scene after = scene_;
  after.gibbon = g;
  validate(after);
  after.path.reset();
  push(new SceneCommand(this, scene_, after, "Change gibbon parameters"));
}

void Document::generate(const SamplingParams& p, int attempts) {
  RegenerateResult r = sample_until_path(p, scene_.gibbon, attempts);
  Scene after = std::move(r.scene);
  validate(after);
  push(new SceneCommand(this, scene_, after, QString("Generate %1 handholds (seed %2)").arg(after.handholds.size()).arg(r.seed)));
}

void Document::replace_scene(Scene scene, const QString& what) {
  validate(scene);
  push(new SceneCommand(this, scene_, std::move(scene), what));
}

void Document::set_fps(double fps) {
  PlanSettings after = plan_settings_;
  after.fps = fps;
  push_settings(std::move(after), "Change frame rate");
}

void Document::set_solver(const std::string& solver) {
  PlanSettings after = plan_settings_;
  after.solver = solver;
  push_settings(std::move(after), "Change solver");
}

void Document::set_preset(const std::string& p) {
  PlanSettings after = plan_settings_;
  after.physics = physics_preset(p);  // throws for an unknown name; a preset resets the springs
  after.physics_preset = p;
  push_settings(std::move(after), "Change physics preset");
}

}  // namespace brachiate::editor
