#include "timeline_dock.hpp"

#include <QCheckBox>
#include <QComboBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QPushButton>
#include <QSlider>
#include <algorithm>
#include <cmath>

#include "document.hpp"
#include "main_window.hpp"

namespace brachiate::editor {

TimelineDock::TimelineDock(Document* doc, MainWindow* window) : QDockWidget("Timeline", window), doc_(doc), window_(window) {
  setObjectName("timeline_dock");
  auto* w = new QWidget(this);
  auto* l = new QHBoxLayout(w);
  l->setContentsMargins(4, 2, 4, 2);
  play_ = new QPushButton("Play", w);
  play_->setObjectName("play");
  play_->setShortcut(QKeySequence(Qt::Key_Space));
  play_->setToolTip("Play or pause in real time (Space)");
  auto* back = new QPushButton("<", w);
  back->setShortcut(QKeySequence(Qt::Key_Left));
  back->setToolTip("One frame back (Left)");
  auto* fwd = new QPushButton(">", w);
  fwd->setShortcut(QKeySequence(Qt::Key_Right));
  fwd->setToolTip("One frame on (Right)");
  slider_ = new QSlider(Qt::Horizontal, w);
  slider_->setObjectName("time_slider");
  slider_->setToolTip("The time in the animation, in frames; drag to scrub");
  label_ = new QLabel("frame 0, 0.00 s", w);
  label_->setToolTip("Current frame and time, seconds");
  loop_ = new QCheckBox("loop", w);
  loop_->setChecked(true);
  loop_->setToolTip("Start again at the end");
  speed_ = new QComboBox(w);
  speed_->setObjectName("speed");
  for (double s : {0.25, 0.5, 1.0, 2.0}) speed_->addItem(QString("%1x").arg(s), s);
  speed_->setCurrentIndex(2);
  speed_->setToolTip("Playback speed: 1x is real time (frames are dropped when drawing is slower)");
  rate_ = new QLabel(w);
  rate_->setObjectName("playback_rate");
  rate_->setToolTip("Frames drawn per second while playing, of the animation's frame rate; the rest are dropped to keep time");
  rate_->setMinimumWidth(rate_->fontMetrics().horizontalAdvance("drawn 120 of 120 fps"));
  l->addWidget(back);
  l->addWidget(play_);
  l->addWidget(fwd);
  l->addWidget(slider_, 1);
  l->addWidget(label_);
  l->addWidget(loop_);
  l->addWidget(speed_);
  l->addWidget(rate_);
  tick_.setTimerType(Qt::PreciseTimer);
  connect(&tick_, &QTimer::timeout, this, [this] { advance(); });
  connect(play_, &QPushButton::clicked, this, [this] { set_playing(!playing()); });
  connect(speed_, QOverload<int>::of(&QComboBox::activated), this, [this](int) {
    if (playing()) set_playing(true);  // the clock starts again from now at the new speed
  });
  connect(back, &QPushButton::clicked, this, [this] { step(-1); });
  connect(fwd, &QPushButton::clicked, this, [this] { step(1); });
  connect(slider_, &QSlider::valueChanged, this, [this](int v) {
    if (!refreshing_ && doc_->has_animation()) window_->set_time(v / doc_->fps());
  });
  w->setMaximumHeight(60);
  setWidget(w);
}

void TimelineDock::step(int d) {
  if (!doc_->has_animation()) return;
  const double f = std::round(window_->time() * doc_->fps()) + d;
  window_->set_time(std::clamp(f / doc_->fps(), 0.0, doc_->animation().time(doc_->animation().frame_count() - 1)));
}

void TimelineDock::set_playing(bool on) {
  if (on && doc_->has_animation()) {
    if (window_->time() >= doc_->animation().end_time - 1e-9) window_->set_time(0.0);  // from the start again
    start_time_ = window_->time();
    clock_.start();
    rate_clock_.start();
    drawn_ = 0;
    last_frame_ = -1;
    tick_.start(std::max(1, static_cast<int>(1000.0 / doc_->fps() / 2)));  // twice per frame: none is late by a whole one
    play_->setText("Pause");
  } else {
    tick_.stop();
    play_->setText("Play");
    achieved_ = 0.0;
    rate_->clear();
  }
}

void TimelineDock::advance() {
  if (!doc_->has_animation()) return set_playing(false);
  const double end = doc_->animation().end_time;
  double t = start_time_ + 1e-9 * static_cast<double>(clock_.nsecsElapsed()) * speed_->currentData().toDouble();
  if (t > end) {
    if (loop_->isChecked() && end > 0) {
      t = std::fmod(t, end);
      start_time_ = t;
      clock_.start();
    } else {
      window_->set_time(end);
      return set_playing(false);
    }
  }
  // The frame of this moment; one that is not due yet is not drawn twice.
  const long long frame = std::llround(std::floor(t * doc_->fps() + 1e-9));
  if (frame != last_frame_) {
    last_frame_ = frame;
    ++drawn_;
    window_->set_time(static_cast<double>(frame) / doc_->fps());
  }
  const double window_s = 1e-9 * static_cast<double>(rate_clock_.nsecsElapsed());
  if (window_s >= 0.5) {
    achieved_ = drawn_ / window_s;
    const double wanted = doc_->fps() * speed_->currentData().toDouble();
    rate_->setText(QString("drawn %1 of %2 fps").arg(std::lround(achieved_)).arg(std::lround(wanted)));
    rate_->setStyleSheet(achieved_ < 0.9 * wanted ? "color: #b05a00;" : "");
    drawn_ = 0;
    rate_clock_.start();
  }
}

void TimelineDock::refresh() {
  refreshing_ = true;
  if (doc_->has_animation()) slider_->setRange(0, static_cast<int>(doc_->animation().frame_count() - 1));
  else slider_->setRange(0, 0);
  refreshing_ = false;
}

void TimelineDock::show_time(double t) {
  refreshing_ = true;
  const int frame = doc_->has_animation() ? static_cast<int>(std::lround(t * doc_->fps())) : 0;
  if (doc_->has_animation()) slider_->setValue(frame);
  label_->setText(QString("frame %1, %2 s").arg(frame).arg(QString::number(t, 'f', 2)));
  refreshing_ = false;
}

}  // namespace brachiate::editor
