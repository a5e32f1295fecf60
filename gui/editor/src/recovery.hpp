#pragma once
// Crash recovery: each editor window autosaves its unsaved document (scene, plan settings and
// camera bookmarks, with the name of the file it came from) to a recovery file of its own in the
// recovery folder, and holds a lock file beside it while it lives. A recovery file whose lock is
// no longer held (its editor was killed or crashed) is offered at the next start; one whose
// editor still runs is never offered to another window.
#include <QDateTime>
#include <QLockFile>
#include <QString>
#include <memory>
#include <vector>

#include <brachiate/scene_document.hpp>

namespace brachiate::editor {

class Recovery {
 public:
  // BRACHIATE_RECOVERY_DIR, else the application data folder's "recovery".
  static QString default_folder();
  explicit Recovery(QString folder = default_folder());
  ~Recovery();
  QString folder() const { return folder_; }
  QString file() const;  // this window's recovery file (may not exist yet)

  // Writes this window's recovery file atomically; throws brachiate::Error.
  void write(SceneDocument d, const QString& source_file);
  void remove();  // a clean exit or a save: nothing to recover

  // A recovery file left by an editor that did not close, locked by this window until it is
  // recovered or discarded (so two new windows never both take it).
  struct Orphan {
    QString file;
    QString source;  // the scene file the edits were made to; empty for an untitled document
    QDateTime written;
    std::shared_ptr<QLockFile> lock;
  };
  // Newest first. With `source` given, only the orphans of that scene file (compared as
  // canonical paths); without, all.
  std::vector<Orphan> orphans(const QString& source = QString(), bool any = true) const;
  static void discard(const Orphan& o);  // removes its file and lock

 private:
  QString folder_;
  QString base_;  // recovery-<pid>-<window>
  std::unique_ptr<QLockFile> lock_;
};

}  // namespace brachiate::editor
