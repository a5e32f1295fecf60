#include "messages_dock.hpp"

#include <QApplication>
#include <QClipboard>
#include <QHBoxLayout>
#include <QListWidget>
#include <QPushButton>
#include <QTime>
#include <QVBoxLayout>

namespace brachiate::editor {

MessagesDock::MessagesDock(QWidget* parent) : QDockWidget("Messages", parent) {
  setObjectName("messages_dock");
  auto* w = new QWidget(this);
  list_ = new QListWidget(w);
  list_->setObjectName("messages");
  list_->setWordWrap(true);  // the full text, however long
  list_->setTextElideMode(Qt::ElideNone);
  list_->setSelectionMode(QAbstractItemView::ExtendedSelection);
  list_->setToolTip("Every status message, error and diagnostic, newest first");
  auto* copy = new QPushButton("Copy", w);
  copy->setToolTip("Copy the selected messages (all when none is selected) to the clipboard");
  auto* clear = new QPushButton("Clear", w);
  clear->setToolTip("Forget the messages shown here");
  connect(copy, &QPushButton::clicked, this, [this] {
    QStringList lines;
    for (int r = 0; r < list_->count(); ++r)
      if (list_->selectedItems().isEmpty() || list_->item(r)->isSelected()) lines << list_->item(r)->text();
    QApplication::clipboard()->setText(lines.join('\n'));
  });
  connect(clear, &QPushButton::clicked, list_, &QListWidget::clear);
  auto* l = new QVBoxLayout(w);
  l->setContentsMargins(2, 2, 2, 2);
  l->addWidget(list_, 1);
  auto* row = new QHBoxLayout;
  row->addStretch(1);
  row->addWidget(copy);
  row->addWidget(clear);
  l->addLayout(row);
  setWidget(w);
}

void MessagesDock::add(const QString& text, MessageKind kind) {
  auto* item = new QListWidgetItem(QTime::currentTime().toString("hh:mm:ss") + "  " + text);
  item->setData(Qt::UserRole, text);
  item->setToolTip(text);
  if (kind == MessageKind::Error) item->setForeground(QColor(190, 30, 30));
  list_->insertItem(0, item);
  while (list_->count() > kKept) delete list_->takeItem(list_->count() - 1);
}

int MessagesDock::count() const { return list_->count(); }

QString MessagesDock::text(int row) const {
  const QListWidgetItem* i = list_->item(row);
  return i ? i->data(Qt::UserRole).toString() : QString();
}

}  // namespace brachiate::editor
