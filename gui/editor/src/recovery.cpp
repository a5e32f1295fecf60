#include "recovery.hpp"

#include <QCoreApplication>
#include <QDir>
#include <QFileInfo>
#include <QStandardPaths>
#include <atomic>

namespace brachiate::editor {

namespace {
std::atomic<int> g_windows{0};

QString canonical(const QString& file) {
  const QFileInfo i(file);
  return i.exists() ? i.canonicalFilePath() : i.absoluteFilePath();
}
}  // namespace

QString Recovery::default_folder() {
  if (qEnvironmentVariableIsSet("BRACHIATE_RECOVERY_DIR")) return qEnvironmentVariable("BRACHIATE_RECOVERY_DIR");
  return QStandardPaths::writableLocation(QStandardPaths::AppDataLocation) + "/recovery";
}

Recovery::Recovery(QString folder) : folder_(std::move(folder)) {
  QDir().mkpath(folder_);
  base_ = QString("recovery-%1-%2").arg(QCoreApplication::applicationPid()).arg(g_windows++);
  lock_ = std::make_unique<QLockFile>(folder_ + "/" + base_ + ".lock");
  lock_->setStaleLockTime(0);  // stale only when its process is gone, however old
  lock_->tryLock(0);
}

Recovery::~Recovery() = default;  // the lock file goes with it; the recovery file stays if any

QString Recovery::file() const { return folder_ + "/" + base_ + ".json"; }

void Recovery::write(SceneDocument d, const QString& source_file) {
  d.editor.unsaved_edits_of = source_file.isEmpty() ? std::string() : canonical(source_file).toStdString();
  save_scene_document(d, file().toStdString());
}

void Recovery::remove() { QFile::remove(file()); }

std::vector<Recovery::Orphan> Recovery::orphans(const QString& source, bool any) const {
  std::vector<Orphan> out;
  const QString want = source.isEmpty() ? QString() : canonical(source);
  const QFileInfoList files = QDir(folder_).entryInfoList({"recovery-*.json"}, QDir::Files, QDir::Time);
  for (const QFileInfo& f : files) {
    if (f.completeBaseName() == base_) continue;
    auto lock = std::make_shared<QLockFile>(f.absolutePath() + "/" + f.completeBaseName() + ".lock");
    lock->setStaleLockTime(0);
    if (!lock->tryLock(0)) continue;  // its editor is still running
    Orphan o{f.absoluteFilePath(), QString(), f.lastModified(), lock};
    try {
      o.source = QString::fromStdString(load_scene_document(f.absoluteFilePath().toStdString()).editor.unsaved_edits_of);
    } catch (const std::exception&) {
      // Unreadable: offered all the same, so the artist hears of it; loading it says why.
    }
    if (!want.isEmpty() ? o.source == want : (any || o.source.isEmpty())) out.push_back(std::move(o));
  }
  return out;
}

void Recovery::discard(const Orphan& o) {
  QFile::remove(o.file);
  if (o.lock) o.lock->unlock();  // removes the lock file
}

}  // namespace brachiate::editor
