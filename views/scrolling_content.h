#pragma once
#include <QFrame>
#include <QScrollArea>
#include <QVBoxLayout>
#include <QWidget>

namespace cw::views {

/** Fills `panel` with a frameless scroll area and returns the widget inside it, where the
 *  panel's content goes: a dock's panel then scrolls instead of asking the dock area for its
 *  full height (which would grow the window). */
inline QWidget* scrollingContent(QWidget* panel) {
  auto* outer = new QVBoxLayout(panel);
  outer->setContentsMargins(0, 0, 0, 0);
  auto* scroll = new QScrollArea(panel);
  scroll->setWidgetResizable(true);
  scroll->setFrameShape(QFrame::NoFrame);
  outer->addWidget(scroll);
  auto* content = new QWidget(scroll);
  scroll->setWidget(content);
  return content;
}

}  // namespace cw::views
