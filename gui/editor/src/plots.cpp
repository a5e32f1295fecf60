#include "plots.hpp"

#include <vtkAxis.h>
#include <vtkChartLegend.h>
#include <vtkChartXY.h>
#include <vtkContextScene.h>
#include <vtkContextView.h>
#include <vtkFloatArray.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkNew.h>
#include <vtkPen.h>
#include <vtkPlot.h>
#include <vtkRenderer.h>
#include <vtkTable.h>

#include "document.hpp"

namespace brachiate::editor {

namespace {
vtkFloatArray* column(vtkTable* t, const char* name) {
  vtkNew<vtkFloatArray> a;
  a->SetName(name);
  t->AddColumn(a);
  return vtkFloatArray::SafeDownCast(t->GetColumnByName(name));
}
}  // namespace

Plots::Plots(Document* doc, QWidget* parent) : QVTKOpenGLStereoWidget(parent), doc_(doc) {
  vtkNew<vtkGenericOpenGLRenderWindow> window;
  setRenderWindow(window);
  view_ = vtkContextView::New();
  view_->SetRenderWindow(window);
  view_->GetRenderer()->SetBackground(1, 1, 1);
  chart_ = vtkChartXY::New();
  chart_->SetShowLegend(true);
  // The legend above the plot area, not over the curves; speed on its own axis at the right.
  chart_->GetLegend()->SetInline(false);
  chart_->GetLegend()->SetHorizontalAlignment(vtkChartLegend::CENTER);
  chart_->GetLegend()->SetVerticalAlignment(vtkChartLegend::TOP);
  chart_->GetAxis(vtkAxis::BOTTOM)->SetTitle("time, s");
  chart_->GetAxis(vtkAxis::LEFT)->SetTitle("height and E / mg, m");
  chart_->GetAxis(vtkAxis::RIGHT)->SetTitle("speed, m/s");
  view_->GetScene()->AddItem(chart_);
  table_ = vtkTable::New();
  cursor_table_ = vtkTable::New();
  bounds_table_ = vtkTable::New();
  redraw_.setSingleShot(true);
  redraw_.setInterval(kRedrawIntervalMs);
  connect(&redraw_, &QTimer::timeout, this, [this] { redraw_chart(); });
  connect(doc_, &Document::changed, this, [this] {
    rebuild();
    if (!redraw_.isActive()) redraw_.start();  // throttle, not debounce: a long drag still updates
  });
  rebuild();
  redraw_chart();
}

std::string Plots::axis_title(int axis) const { return chart_->GetAxis(axis)->GetTitle(); }
int Plots::speed_axis_corner() const { return chart_->GetNumberOfPlots() > 1 ? chart_->GetPlotCorner(chart_->GetPlot(1)) : -1; }

Plots::~Plots() {
  table_->Delete();
  cursor_table_->Delete();
  bounds_table_->Delete();
  chart_->Delete();
  view_->Delete();
}

void Plots::rebuild() {
  for (auto& s : series_) s.clear();
  if (!doc_->has_animation()) return;
  const Animation& a = doc_->animation();
  const double g = std::max(1e-9, glm::length(doc_->scene().world.gravity));
  const Vec3 up = -doc_->scene().world.gravity / g;
  const std::size_t n = a.frames.size();
  for (auto& s : series_) s.reserve(n);
  for (std::size_t f = 0; f < n; ++f) {
    const Vec3 x = a.frames[f].body();
    const Vec3 vel = f + 1 < n ? (a.frames[f + 1].body() - x) * a.fps : (f > 0 ? (x - a.frames[f - 1].body()) * a.fps : Vec3{0.0});
    const double height = glm::dot(x, up);
    const double speed = glm::length(vel);
    const double energy = height + 0.5 * speed * speed / g;  // mechanical energy per m g: metres
    const double row[4] = {a.time(f), height, speed, energy};
    for (int c = 0; c < 4; ++c) series_[c].push_back(row[c]);
  }
}

void Plots::showEvent(QShowEvent* e) {
  QVTKOpenGLStereoWidget::showEvent(e);
  if (stale_) redraw_chart();
}

void Plots::redraw_chart() {
  stale_ = !isVisible();  // a hidden tab is drawn when it is shown
  if (stale_) return;
  chart_->ClearPlots();
  if (series_[0].empty()) {
    renderWindow()->Render();
    return;
  }
  table_->Initialize();
  vtkFloatArray* cols[4] = {column(table_, "time"), column(table_, "body height"), column(table_, "speed"),
                            column(table_, "energy / mg")};
  const std::size_t n = series_[0].size();
  table_->SetNumberOfRows(static_cast<vtkIdType>(n));
  for (int c = 0; c < 4; ++c)
    for (std::size_t f = 0; f < n; ++f) cols[c]->SetValue(static_cast<vtkIdType>(f), static_cast<float>(series_[c][f]));
  const unsigned char colours[3][3] = {{40, 110, 200}, {220, 120, 30}, {60, 160, 80}};
  for (int c = 1; c <= 3; ++c) {
    vtkPlot* p = chart_->AddPlot(vtkChart::LINE);
    p->SetInputData(table_, 0, c);
    p->SetColor(colours[c - 1][0], colours[c - 1][1], colours[c - 1][2], 255);
    p->SetWidth(2.0);
    if (c == 2) chart_->SetPlotCorner(p, 1);  // speed: bottom and right axes
  }
  // Swing boundaries as points on the time axis.
  const Animation& a = doc_->animation();
  bounds_table_->Initialize();
  auto* bt = column(bounds_table_, "swing start");
  auto* by = column(bounds_table_, "swings");
  bounds_table_->SetNumberOfRows(static_cast<vtkIdType>(a.swings.size()));
  for (std::size_t i = 0; i < a.swings.size(); ++i) {
    bt->SetValue(static_cast<vtkIdType>(i), static_cast<float>(a.swings[i].start_time));
    by->SetValue(static_cast<vtkIdType>(i), static_cast<float>(0.0));
  }
  vtkPlot* marks = chart_->AddPlot(vtkChart::POINTS);
  marks->SetInputData(bounds_table_, 0, 1);
  marks->SetColor(120, 120, 120, 255);
  marks->SetLegendVisibility(false);
  // The cursor: a vertical line at the current time.
  cursor_table_->Initialize();
  column(cursor_table_, "t");
  column(cursor_table_, "now");
  cursor_table_->SetNumberOfRows(2);
  vtkPlot* cur = chart_->AddPlot(vtkChart::LINE);
  cur->SetInputData(cursor_table_, 0, 1);
  cur->SetColor(200, 30, 30, 255);
  cur->SetWidth(1.5);
  cur->SetLegendVisibility(false);
  set_time(cursor_);
}

void Plots::set_time(double t) {
  cursor_ = t;
  if (series_[1].empty() || redraw_.isActive()) return;  // a scheduled redraw shows the cursor
  const double top = *std::max_element(series_[3].begin(), series_[3].end());  // energy, the highest left-axis curve
  cursor_table_->SetValue(0, 0, t);
  cursor_table_->SetValue(0, 1, 0.0);
  cursor_table_->SetValue(1, 0, t);
  cursor_table_->SetValue(1, 1, top);
  cursor_table_->Modified();
  if (isVisible()) {  // a hidden tab costs nothing while the timeline plays
    renderWindow()->Render();
    update();
  }
}

}  // namespace brachiate::editor
