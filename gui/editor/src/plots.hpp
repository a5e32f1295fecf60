#pragma once
// The plots dock: body height and mechanical energy (as a height, E / (m g)) in metres on the
// left axis, speed in m/s on the right, over time, with a cursor at the current time and the swing
// boundaries marked; the legend sits above the curves. VTK charts.
#include <QTimer>
#include <QVTKOpenGLStereoWidget.h>

#include <string>
#include <vector>

class vtkChartXY;
class vtkContextView;
class vtkTable;

namespace brachiate::editor {

class Document;

// A window container like the viewport (see viewport.hpp): no QOpenGLWidget in the main window.
class Plots : public QVTKOpenGLStereoWidget {
  Q_OBJECT
 public:
  explicit Plots(Document* doc, QWidget* parent = nullptr);
  ~Plots() override;
  void set_time(double t);
  // What is plotted, for the tests: per frame time, height, speed, energy height.
  const std::vector<double>& series(int column) const { return series_[column]; }
  double cursor() const { return cursor_; }
  std::string axis_title(int vtk_axis) const;  // vtkAxis::LEFT, RIGHT, BOTTOM
  int speed_axis_corner() const;               // 1: the speed curve is on the right axis
  // True while the series are newer than the chart (a redraw is scheduled).
  bool chart_pending() const { return redraw_.isActive(); }
  static constexpr int kRedrawIntervalMs = 200;

 private:
  void showEvent(QShowEvent* e) override;
  void rebuild();     // the series, at once
  void redraw_chart(); // the chart from the series
  Document* doc_;
  vtkContextView* view_;
  vtkChartXY* chart_;
  vtkTable* table_;
  vtkTable* cursor_table_;
  vtkTable* bounds_table_;
  std::vector<double> series_[4];
  double cursor_ = 0.0;
  // A drag changes the document many times a second; the chart redraws at most every
  // kRedrawIntervalMs meanwhile, so the viewport keeps the frame budget.
  QTimer redraw_;
  bool stale_ = false;  // the chart waits for the dock to be shown
};

}  // namespace brachiate::editor
