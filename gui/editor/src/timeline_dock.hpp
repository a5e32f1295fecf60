#pragma once
// The Timeline dock: play and pause (Space), step a frame (Left, Right), the time slider, loop
// and speed. Playback keeps real time: each tick shows the frame of the wall-clock moment, so
// when drawing is slower than the frame rate, frames are dropped, and the rate achieved is shown
// beside the speed ("1x" is real time).
#include <QDockWidget>
#include <QElapsedTimer>
#include <QTimer>

class QSlider;
class QLabel;
class QPushButton;
class QCheckBox;
class QComboBox;

namespace brachiate::editor {

class Document;
class MainWindow;

class TimelineDock : public QDockWidget {
  Q_OBJECT
 public:
  TimelineDock(Document* doc, MainWindow* window);
  void show_time(double t);  // the slider and label, without emitting anything
  void refresh();            // the slider's range from the animation
  void set_playing(bool on);
  bool playing() const { return tick_.isActive(); }
  // Frames drawn per second of wall time over the last half second of playback (0 when stopped).
  double achieved_fps() const { return achieved_; }
  QSlider* slider() { return slider_; }
  QComboBox* speed() { return speed_; }
  QCheckBox* loop() { return loop_; }
  QPushButton* play_button() { return play_; }
  QLabel* rate_label() { return rate_; }
  void step(int frames);

 private:
  void advance();
  Document* doc_;
  MainWindow* window_;
  QSlider* slider_;
  QLabel* label_;
  QLabel* rate_;
  QPushButton* play_;
  QCheckBox* loop_;
  QComboBox* speed_;
  QTimer tick_;
  QElapsedTimer clock_, rate_clock_;
  double start_time_ = 0.0;  // animation time when the clock started
  long long last_frame_ = -1;
  int drawn_ = 0;
  double achieved_ = 0.0;
  bool refreshing_ = false;
};

}  // namespace brachiate::editor
