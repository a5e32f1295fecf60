#pragma once
// The brachiate editor's main window: the viewport in the centre, docks around it (each dock is
// its own class and file: swings_dock, handhold_dock, parameters_dock, timeline_dock,
// messages_dock, python_console, plots). Menus are built in menus.cpp, exports in export.cpp.
#include <QFutureWatcher>
#include <QMainWindow>
#include <QPointer>
#include <QProgressDialog>
#include <QTimer>
#include <atomic>
#include <memory>
#include <optional>
#include <vector>

#include "branch_holds.hpp"
#include "document.hpp"
#include "messages_dock.hpp"

class QTableWidget;
class QDoubleSpinBox;
class QSlider;
class QLabel;
class QMenu;

namespace brachiate::editor {

class Viewport;
class PythonConsole;
class Plots;
class Recovery;
class SwingsDock;
class HandholdDock;
class ParametersDock;
class TimelineDock;

// Help > Shortcuts: every key and mouse action, in the guide's order.
const std::vector<std::pair<QString, QString>>& shortcut_table();

class MainWindow : public QMainWindow {
  Q_OBJECT
 public:
  explicit MainWindow(QWidget* parent = nullptr);
  ~MainWindow() override;  // stops a video being rendered

  Document* document() { return &doc_; }
  Viewport* viewport() { return viewport_; }
  PythonConsole* console() { return console_; }
  Plots* plots() { return plots_; }
  SwingsDock* swings() { return swings_; }
  QTableWidget* swings_table();
  TimelineDock* timeline_dock() { return timeline_; }
  ParametersDock* parameters() { return parameters_; }
  QDoubleSpinBox* coordinate(int axis);
  QSlider* timeline();
  QAction* action(const QString& name);  // by objectName, e.g. "undo", "export_gltf"

  bool open_file(const QString& file);  // false (and a message) when the file is refused
  bool save_file(const QString& file);    // atomic; false (and a message) on failure
  // File > Import Geometry without its dialog: false (and a message) when the mesh is refused.
  bool import_geometry(const QString& file);
  // By extension: .glb .gltf .bvh .csv .json .usdc .usda .usdz .png .mp4. An MP4 renders on a worker thread from a
  // copy of the animation (editing goes on meanwhile) with a progress dialog that can cancel; true
  // then means started, and video_finished() reports the end.
  bool export_file(const QString& file);
  void export_to(const QString& file);  // the same, throwing brachiate::Error instead of a message
  bool exporting_video() const { return video_ != nullptr; }
  QString last_video_error() const { return last_video_error_; }  // of the last video finished
  void cancel_video();  // a cancelled video leaves no file
  QString wait_for_video();  // blocks until the video is written; its error, or empty
  void set_video_size(int width, int height) { video_size_ = {width, height}; }
  // Frames rendered so far and in all, of the video being exported.
  std::pair<std::size_t, std::size_t> video_progress() const;
  // Recovery (recovery.hpp): the unsaved document is autosaved `delay_ms` after each edit to
  // this window's recovery file in `folder` (BRACHIATE_RECOVERY_DIR by default).
  void set_recovery(const QString& folder, int delay_ms = 1000);
  Recovery* recovery() { return recovery_.get(); }
  void autosave_now();
  // Offers the newest recovery file left by an editor that did not close: of the open scene file
  // when one is open, else of any. `ask` false recovers without a dialog. True when recovered.
  bool offer_recovery(bool ask = true);
  void set_time(double t);
  double time() const { return time_; }
  // A status message: shown in the status bar (newest) and kept in full in the Messages dock.
  void message(const QString& text, MessageKind kind = MessageKind::Info);
  QString last_message() const { return last_message_; }
  MessagesDock* messages() { return messages_; }
  void show_error(const QString& what);  // a message, and a dialog unless BRACHIATE_NO_DIALOGS
  // Off while Python code runs (its edits are one undo step; the artist's would mix in).
  bool editing_enabled() const { return editing_enabled_; }
  // Samples a forest off the GUI thread (File > Generate Handholds); generated() tells the end.
  void generate(const SamplingParams& p);
  // Edit > Handholds from Geometry without its dialog: the mesh's branches found (unless known) and
  // handholds placed on them off the GUI thread, with a progress dialog whose Cancel leaves the
  // scene unchanged; the result is one undoable edit. branch_holds_finished() tells the end.
  void handholds_from_geometry(const BranchHoldsRequest& r);
  bool branch_holds_running() const { return branch_job_ && branch_job_->request.has_value(); }
  void cancel_branch_holds();  // the worker stops before the flow's next step
  // View > Snap to Branches: dragged handholds stay on top of their nearest branch. The mesh's
  // branches are found in the background when first needed (snapping is to the nearest surface
  // point until then). Persisted across sessions.
  void set_snap_to_branches(bool on);
  void run_script(const QString& file);  // in the console, in the background
  void add_bookmark(const QString& name);  // the current view, undoable
  int shortcuts_shown() const { return shortcuts_shown_; }  // rows of the last Help > Shortcuts

 signals:
  void video_finished(const QString& file, const QString& error);  // error empty: written
  void generated();
  void branch_holds_finished(bool applied);  // applied false: cancelled or refused, scene unchanged

 protected:
  void closeEvent(QCloseEvent* e) override;

 private:
  void build_menus();  // menus.cpp: one function a menu
  void build_file_menu();
  void build_edit_menu();
  void build_view_menu();
  void build_help_menu();
  void build_docks();
  void refresh();
  void update_title();
  void problem(const QString& text);
  bool maybe_save();
  void add_recent(const QString& file);
  void fill_bookmarks();
  void generate_dialog();
  void set_editing_enabled(bool on);
  void branch_holds_dialog();
  void find_branches_for_snapping();
  // Document::prepare on a worker while the window stays drawn, behind a progress dialog whose
  // Cancel returns nothing. Throws brachiate::Error for a document it refuses.
  std::optional<PreparedDocument> prepare_document(SceneDocument d, const QString& file, const QString& what);
  bool opening_ = false;
  // Waits (the window drawn, behind a progress dialog) for the document's clear plan on its
  // worker; false when cancelled. What is exported or rendered is then the clear path.
  bool wait_for_clear_plan(const QString& what);

  Document doc_;
  Viewport* viewport_ = nullptr;
  PythonConsole* console_ = nullptr;
  Plots* plots_ = nullptr;
  SwingsDock* swings_ = nullptr;
  HandholdDock* handhold_ = nullptr;
  ParametersDock* parameters_ = nullptr;
  TimelineDock* timeline_ = nullptr;
  MessagesDock* messages_ = nullptr;
  QMenu* recent_menu_ = nullptr;
  QMenu* bookmarks_menu_ = nullptr;
  QLabel* status_ = nullptr;       // the newest message (a permanent widget: menus do not wipe it)
  QLabel* plan_status_ = nullptr;  // the path's summary, or why there is none
  QString last_message_, last_problem_;
  QTimer autosave_timer_;
  std::unique_ptr<Recovery> recovery_;
  double time_ = 0.0;
  bool editing_enabled_ = true;
  int shortcuts_shown_ = 0;
  // The MP4 export under way, if any.
  struct Video {
    std::atomic<std::size_t> done{0}, total{0};
    std::atomic<bool> cancel{false};
    std::unique_ptr<QFutureWatcher<QString>> watcher = std::make_unique<QFutureWatcher<QString>>();
    QPointer<QProgressDialog> dialog;  // deleted with the Video, and with it its polling timer
    QString file;
    ~Video();
  };
  std::unique_ptr<Video> video_;
  std::pair<int, int> video_size_{1280, 720};
  QString last_video_error_;
  void start_video(const QString& file);
  void stop_video();
  // The branch search under way (branch_holds.cpp): for Handholds from Geometry (request set,
  // with a progress dialog) or, in the background, for snapping.
  struct BranchJob {
    struct Outcome {
      std::vector<Branch> branches;
      std::optional<BranchHolds> holds;
      std::shared_ptr<ReachGraph> graph;  // the new scene's, with its clear plan's blocks (a mesh only)
      std::shared_ptr<SwingMemo> memo;    // the swings its clear plan solved (with `settings`)
      std::shared_ptr<const BlendSolver> solver;  // the memo's, kept alive with it
      QString error;
      bool cancelled = false;
    };
    std::optional<BranchHoldsRequest> request;
    Scene before;              // the scene it started from
    PlanSettings settings;     // the document's plan settings it started with
    const void* mesh = nullptr;  // the mesh it ran on (its vertex storage)
    std::atomic<bool> cancel{false};
    std::atomic<double> done{0.0};
    std::unique_ptr<QFutureWatcher<Outcome>> watcher = std::make_unique<QFutureWatcher<Outcome>>();
    QPointer<QProgressDialog> dialog;
    ~BranchJob();
  };
  std::unique_ptr<BranchJob> branch_job_;
  const void* branches_searched_ = nullptr;  // the mesh a background search last ran on
  void start_branch_job(std::optional<BranchHoldsRequest> request);
  void finish_branch_job(BranchJob* job);
  void stop_branch_job();
};

}  // namespace brachiate::editor
