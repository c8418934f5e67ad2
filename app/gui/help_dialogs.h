#pragma once
#include <QString>

class QDialog;
class QWidget;

namespace cw::app {

/** Help > Quick Start: the workflow in one page, with the shortcuts. Non-modal; Esc or Close. */
QDialog* makeQuickStartDialog(QWidget* parent);
/** The Quick Start page's text (rich text), for the dialog and its test. */
QString quickStartText();
/** Help > About: name, version, what it is, the libraries it stands on. */
void showAboutDialog(QWidget* parent, const QString& version);

}  // namespace cw::app
