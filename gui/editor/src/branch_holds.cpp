// Handholds from the scene's mesh: the computation (find_branches, place_on_branches, on_branch)
// and the main window's dialog and worker for it.
#include "branch_holds.hpp"

#include <brachiate/error.hpp>

#include <QAction>
#include <QComboBox>
#include <QDialog>
#include <QDialogButtonBox>
#include <QDoubleSpinBox>
#include <QFontMetrics>
#include <QFormLayout>
#include <QLabel>
#include <QLocale>
#include <QSettings>
#include <QSpinBox>
#include <QtConcurrent/QtConcurrentRun>
#include <algorithm>
#include <cmath>
#include <limits>

#include "main_window.hpp"
#include "viewport.hpp"

namespace brachiate::editor {

std::vector<Branch> find_branches(const Geometry& mesh, const std::function<bool(double)>& progress) {
  SkeletonParams p;
  p.progress = progress;
  return skeleton_branches(mesh, p);
}

BranchHolds place_on_branches(const Scene& scene, const Geometry& mesh, std::vector<Branch> branches,
                              const BranchHoldsRequest& request) {
  BranchHolds out;
  out.scene = scene;
  const bool replace = request.replace || scene.handholds.empty();
  if (replace) {
    place_handholds_on_branches(out.scene, branches, mesh, request.sampling);  // throws for < 2
    out.added = out.scene.handholds.size();
    out.branches = std::move(branches);
    return out;
  }
  HandholdId next_id = 0;
  std::int64_t next_branch = 0;
  for (const Handhold& h : scene.handholds) {
    next_id = std::max(next_id, h.id + 1);
    if (h.branch) next_branch = std::max(next_branch, *h.branch + 1);
  }
  // The new holds' branch ids after the scene's (a branch id never names two branches); the
  // branches themselves are kept as found, so a later run on them draws as the first did.
  std::vector<Branch> shifted = branches;
  for (Branch& b : shifted) b.id += next_branch;
  HandholdSamplingParams p = request.sampling;
  p.first_id = next_id;
  std::vector<Handhold> drawn = sample_handholds(shifted, mesh, p);
  for (Handhold& h : drawn) {
    bool free = true;
    for (const Handhold& k : scene.handholds)
      if (glm::length(k.position - h.position) < p.min_separation) free = false;
    if (!free) continue;
    h.id = next_id++;
    out.scene.handholds.push_back(h);
    ++out.added;
  }
  if (out.added == 0)
    throw InvalidArgument("no handhold found on " + std::to_string(branches.size()) +
                          " branches away from the scene's; widen the diameter range or lower the spacing");
  out.scene.path.reset();
  out.branches = std::move(branches);
  return out;
}

std::optional<Handhold> on_branch(const Handhold& h, const Vec3& p, const std::vector<Branch>& branches,
                                  const Geometry& mesh) {
  if (mesh.empty()) return std::nullopt;
  Handhold out = h;
  // The nearest centre line point (every segment: a few thousand even for a large forest).
  double best = std::numeric_limits<double>::infinity();
  const Branch* on = nullptr;
  Vec3 centre{0.0}, dir{0.0};
  double radius = 0;
  for (const Branch& b : branches)
    for (std::size_t i = 0; i + 1 < b.points.size() && i + 1 < b.radii.size(); ++i) {
      const Vec3 a = b.points[i], d = b.points[i + 1] - a;
      const double len2 = glm::dot(d, d);
      if (!(len2 > 0)) continue;
      const double t = std::clamp(glm::dot(p - a, d) / len2, 0.0, 1.0);
      const Vec3 c = a + d * t;
      const double dist = glm::length(p - c);
      if (dist < best) {
        best = dist, on = &b, centre = c, dir = d / std::sqrt(len2);
        radius = b.radii[i] + (b.radii[i + 1] - b.radii[i]) * t;
      }
    }
  if (!on) {
    out.position = mesh.closest_point(p);
    return out;
  }
  // On top: up made perpendicular to the branch; on an upright branch, the side towards `p`.
  Vec3 up = Vec3(0, 0, 1) - dir * dir.z;
  if (glm::length(up) < 1e-6) up = (p - centre) - dir * glm::dot(p - centre, dir);
  if (glm::length(up) < 1e-12) up = glm::abs(dir.x) < 0.9 ? glm::cross(dir, Vec3(1, 0, 0)) : glm::cross(dir, Vec3(0, 1, 0));
  up = glm::normalize(up);
  out.position = mesh.closest_point(centre + up * (radius + std::max(0.5 * radius, 0.005)));
  out.radius = std::clamp(radius, 1e-4, 1.0);  // what a scene's handhold may have
  out.branch = on->id;
  out.direction = dir;
  return out;
}

// --- the main window's side ---------------------------------------------------------------------

MainWindow::BranchJob::~BranchJob() { delete dialog; }

void MainWindow::branch_holds_dialog() {
  const Geometry& mesh = doc_.geometry();
  if (mesh.empty()) {
    show_error(doc_.geometry_error().empty()
                   ? QString("Handholds from Geometry: the scene has no mesh; import one first (File > Import Geometry, Ctrl+I)")
                   : QString::fromStdString(doc_.geometry_error()));
    return;
  }
  const HandholdSamplingParams d;
  QDialog dlg(this);
  dlg.setObjectName("branch_holds_dialog");
  dlg.setWindowTitle("Handholds from Geometry");
  dlg.setMinimumWidth(QFontMetrics(dlg.font()).horizontalAdvance(dlg.windowTitle()) + 300);
  auto* form = new QFormLayout(&dlg);
  auto spin = [&](const char* name, double lo, double hi, double v, double step, int dec, const QString& tip) {
    auto* b = new QDoubleSpinBox(&dlg);
    b->setObjectName(name);
    b->setRange(lo, hi);
    b->setDecimals(dec);
    b->setSingleStep(step);
    b->setValue(v);
    b->setToolTip(tip);
    return b;
  };
  QDoubleSpinBox* spacing = spin("branch_holds_spacing", 0.05, 10, d.spacing, 0.1, 2,
                                 "Metres of branch per handhold drawn (one drawn uniformly in each stretch)");
  QDoubleSpinBox* lo = spin("branch_holds_min_diameter", 0.2, 100, 200 * d.min_radius, 0.5, 1,
                            "Thinnest branch a gibbon grasps, centimetres across");
  QDoubleSpinBox* hi = spin("branch_holds_max_diameter", 0.2, 200, 200 * d.max_radius, 0.5, 1,
                            "Thickest branch a gibbon grasps, centimetres across");
  auto* seed = new QSpinBox(&dlg);
  seed->setObjectName("branch_holds_seed");
  seed->setRange(0, 1 << 30);
  seed->setValue(static_cast<int>(d.seed));
  seed->setToolTip("Random seed of the draws along the branches; the same seed places the same handholds");
  auto* mode = new QComboBox(&dlg);
  mode->setObjectName("branch_holds_mode");
  mode->addItem("Replace the scene's handholds");
  mode->addItem("Add to the scene's handholds");
  mode->setToolTip("Replace: the westmost handhold starts, the eastmost is the goal. Add: start and goal stay");
  form->addRow("spacing along branches, m", spacing);
  form->addRow("grasp diameter from, cm", lo);
  form->addRow("grasp diameter to, cm", hi);
  form->addRow("seed", seed);
  form->addRow("handholds", mode);
  const bool known = doc_.branches_known();
  auto* note = new QLabel(&dlg);
  note->setObjectName("branch_holds_note");
  note->setWordWrap(true);
  note->setText(known ? QString("The mesh's %1 branches are known: placing the handholds is quick.").arg(doc_.branches().size())
                      : QString("The branches of this mesh (%1 triangles) are found by mean curvature flow: about "
                                "0.6 s for the bundled 24,000-triangle forest, about 2 minutes for a million triangles; "
                                "a connected part above 200,000 triangles is refused. It runs in the background and "
                                "Cancel stops it.")
                            .arg(QLocale(QLocale::English).toString(static_cast<qulonglong>(mesh.triangle_count()))));
  form->addRow(note);
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel, &dlg);
  form->addRow(buttons);
  connect(buttons, &QDialogButtonBox::accepted, &dlg, [&] {
    if (hi->value() < lo->value()) {
      note->setText("The diameter range is empty: \"to\" must be at least \"from\".");
      return;
    }
    dlg.accept();
  });
  connect(buttons, &QDialogButtonBox::rejected, &dlg, &QDialog::reject);
  if (dlg.exec() != QDialog::Accepted) return;
  BranchHoldsRequest r;
  r.sampling.spacing = spacing->value();
  r.sampling.min_radius = lo->value() / 200.0;
  r.sampling.max_radius = hi->value() / 200.0;
  r.sampling.seed = static_cast<std::uint64_t>(seed->value());
  r.replace = mode->currentIndex() == 0;
  handholds_from_geometry(r);
}

void MainWindow::handholds_from_geometry(const BranchHoldsRequest& r) { start_branch_job(r); }

void MainWindow::find_branches_for_snapping() {
  // Once a mesh: a search that failed (an open mesh) is not started again on every edit.
  const Geometry& mesh = doc_.geometry();
  if (!viewport_->branch_snap() || mesh.empty() || doc_.branches_known() || branch_job_ || branches_searched_ == &mesh.vertices())
    return;
  branches_searched_ = &mesh.vertices();
  start_branch_job(std::nullopt);
}

void MainWindow::start_branch_job(std::optional<BranchHoldsRequest> request) {
  if (branch_job_) {
    if (branch_job_->request) return show_error("Handholds from Geometry is already running; wait for it or cancel it");
    stop_branch_job();  // the background search for snapping gives way (it stops within a flow step)
  }
  const Geometry mesh = doc_.geometry();  // a copy shares the mesh and its tree
  if (mesh.empty()) return show_error("Handholds from Geometry: the scene has no mesh; import one first (File > Import Geometry)");
  branch_job_ = std::make_unique<BranchJob>();
  BranchJob* job = branch_job_.get();
  job->request = request;
  job->before = doc_.scene();
  job->settings = doc_.settings();
  job->mesh = &mesh.vertices();
  std::optional<std::vector<Branch>> known;
  if (doc_.branches_known()) known = doc_.branches();
  if (request) {
    job->dialog = new QProgressDialog(known ? "Placing handholds on the branches ..."
                                            : "Finding the mesh's branches (mean curvature flow) and placing handholds ...",
                                      "Cancel", 0, 1000, this);
    job->dialog->setObjectName("branch_holds_progress");
    job->dialog->setWindowTitle("Handholds from Geometry");
    job->dialog->setWindowModality(Qt::WindowModal);
    job->dialog->setMinimumDuration(300);
    job->dialog->setAutoClose(false);
    job->dialog->setAutoReset(false);
    connect(job->dialog, &QProgressDialog::canceled, this, [this] { cancel_branch_holds(); });
    auto* poll = new QTimer(job->dialog);
    connect(poll, &QTimer::timeout, job->dialog, [job] { job->dialog->setValue(static_cast<int>(1000 * job->done.load())); });
    poll->start(100);
  } else {
    message("Snap to Branches: finding the mesh's branches (mean curvature flow) in the background ...");
  }
  connect(job->watcher.get(), &QFutureWatcher<BranchJob::Outcome>::finished, this, [this, job] { finish_branch_job(job); });
  const Scene before = job->before;
  // The new scene's reach graph and clear plan are built here too, as the document would (its
  // gibbon and gravity are the scene's before): the re-plan after the edit then only takes them.
  std::optional<SwingObstacles> obstacles = request ? doc_.obstacles_for(before) : std::nullopt;
  const std::shared_ptr<const BlendSolver> solver = doc_.make_solver();
  const AnimateOptions animate = doc_.animate_options();
  const PlanSettings settings = doc_.settings();
  job->watcher->setFuture(QtConcurrent::run([job, mesh, known, request, before, obstacles, solver, animate, settings]() {
    BranchJob::Outcome o;
    try {
      auto go_on = [job](double done) {
        job->done = done;
        return !job->cancel.load();
      };
      o.branches = known ? *known : find_branches(mesh, go_on);
      if (request) {
        if (!go_on(1.0)) throw SkeletonCancelled();
        o.holds = place_on_branches(before, mesh, o.branches, *request);
        o.branches = o.holds->branches;
        if (obstacles && !job->cancel.load()) {
          const Scene& s = o.holds->scene;
          std::shared_ptr<ReachGraph> graph = Document::make_graph(s, settings, *obstacles);  // as the re-plan's
          if (s.index_of(s.start) >= 0 && s.index_of(s.goal) >= 0) {
            ClearPlanOptions c;
            c.animate = animate;
            // Off the GUI thread the rounds may go on past the document's 64 a re-plan: some 500
            // holds on the bundled forest take 80 (the 16 after 64 were a 2.2 s freeze after it).
            c.max_rounds = 1000;
            // Through a memo: the document's re-plan takes the swings solved here (offer_graph).
            o.memo = std::make_shared<SwingMemo>(*solver);
            o.solver = solver;
            try {
              (void)clear_plan(*graph, s, s.start, s.goal, mesh, *o.memo, c);
            } catch (const std::exception&) {
              // The document's own re-plan says what is wrong with the scene.
            }
          }
          o.graph = std::move(graph);
        }
      }
    } catch (const SkeletonCancelled&) {
      o.cancelled = true;
    } catch (const std::exception& e) {
      o.error = QString::fromStdString(e.what());
    }
    return o;
  }));
}

void MainWindow::finish_branch_job(BranchJob* job) {
  BranchJob::Outcome o = job->watcher->result();
  const std::optional<BranchHoldsRequest> request = job->request;
  const bool same_mesh = job->mesh == &doc_.geometry().vertices();
  const bool same_scene = job->before == doc_.scene();
  const PlanSettings job_settings = job->settings;
  job->watcher.release()->deleteLater();  // not deleted inside its own signal
  branch_job_.reset();
  bool applied = false;
  if (o.cancelled) {
    if (request) message("Handholds from Geometry cancelled; the scene is unchanged");
  } else if (!o.error.isEmpty()) {
    if (request) show_error(o.error);
    else message("Snap to Branches: " + o.error + "; handholds snap to the nearest surface instead");
  } else if (!same_mesh) {
    if (request) show_error("Handholds from Geometry: the scene's mesh changed meanwhile; nothing was placed (run it again)");
  } else {
    doc_.set_branches(o.branches, doc_.geometry());
    if (!request) {
      message(QString("Snap to Branches: %1 branches found on the mesh").arg(o.branches.size()));
    } else if (!same_scene) {
      show_error("Handholds from Geometry: the scene changed meanwhile; nothing was placed (run it again)");
    } else {
      try {
        const BranchHolds& h = *o.holds;
        if (o.graph) doc_.offer_graph(h.scene, std::move(o.graph), std::move(o.memo), job_settings);
        doc_.replace_scene(h.scene, QString("Handholds from geometry (%1 on %2 branches, seed %3)")
                                        .arg(h.added).arg(h.branches.size()).arg(request->sampling.seed));
        viewport_->select(-1);
        applied = true;
        QString msg = QString("Placed %1 handholds on %2 branches of the mesh (seed %3)%4")
                          .arg(h.added).arg(h.branches.size()).arg(request->sampling.seed)
                          .arg(request->replace ? QString() : QString(", beside the scene's %1").arg(h.scene.handholds.size() - h.added));
        if (!doc_.plan().ok() && doc_.has_scene()) msg += "; " + QString::fromStdString(doc_.plan().no_path.message());
        message(msg);
      } catch (const std::exception& e) {
        show_error(e.what());
      }
    }
  }
  if (request) emit branch_holds_finished(applied);
  find_branches_for_snapping();  // the mesh may have changed meanwhile
}

void MainWindow::set_snap_to_branches(bool on) {
  if (QAction* a = action("snap_to_branches"); a && a->isChecked() != on) return a->setChecked(on);  // comes back here
  QSettings("brachiate", "editor").setValue("snap_to_branches", on);
  viewport_->set_branch_snap(on);
  if (on) find_branches_for_snapping();
}

void MainWindow::cancel_branch_holds() {
  if (branch_job_) branch_job_->cancel = true;  // the worker stops before the flow's next step
}

void MainWindow::stop_branch_job() {
  if (!branch_job_) return;
  branch_job_->cancel = true;
  branch_job_->watcher->waitForFinished();
  branch_job_->watcher->disconnect();
  if (!branch_job_->request) branches_searched_ = nullptr;  // stopped, not failed: it may run again
  branch_job_.reset();
}

}  // namespace brachiate::editor
