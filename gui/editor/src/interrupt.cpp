#include "interrupt.hpp"

#include <QApplication>
#include <QPointer>
#include <QSocketNotifier>
#include <csignal>
#include <fcntl.h>
#include <unistd.h>

#include "main_window.hpp"
#include "python_console.hpp"

namespace brachiate::editor {

namespace {
int g_pipe[2] = {-1, -1};
QPointer<MainWindow> g_target;

void on_sigint(int) {
  const char b = 1;
  [[maybe_unused]] const ssize_t n = ::write(g_pipe[1], &b, 1);  // async-signal-safe
}
}  // namespace

void install_interrupt_handler(MainWindow* window) {
  g_target = window;
  if (g_pipe[0] >= 0) return;
  if (::pipe(g_pipe) != 0) return;
  for (int fd : g_pipe) ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) | O_NONBLOCK);
  auto* notifier = new QSocketNotifier(g_pipe[0], QSocketNotifier::Read, qApp);
  QObject::connect(notifier, &QSocketNotifier::activated, qApp, [] {
    char buf[64];
    while (::read(g_pipe[0], buf, sizeof buf) > 0) {
    }
    if (!g_target) return;
    if (g_target->console()->running()) {
      g_target->console()->interrupt();
      g_target->message("SIGINT: interrupted the running Python code");
    } else {
      g_target->close();
    }
  });
  struct sigaction sa {};
  sa.sa_handler = on_sigint;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;
  ::sigaction(SIGINT, &sa, nullptr);
}

}  // namespace brachiate::editor
