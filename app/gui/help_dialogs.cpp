#include "app/gui/help_dialogs.h"

#include <QDialog>
#include <QDialogButtonBox>
#include <QMessageBox>
#include <QTextBrowser>
#include <QVBoxLayout>

namespace cw::app {

QString quickStartText() {
  return QObject::tr(
      "<h2>Curvework in six steps</h2>"
      "<ol>"
      "<li><b>A surface.</b> File &gt; Import Mesh (<b>Ctrl+I</b>) reads OBJ, OFF, PLY or STL; a mesh with "
      "defects is offered a repair. Or File &gt; Open (<b>Ctrl+O</b>) a project, such as the sample "
      "<i>bunny-network.cwk</i>.</li>"
      "<li><b>Curves to lay out.</b> The Curve Library dock holds the built-in curves; draw your own in its "
      "editor (click: add a point, drag: move it, right-click: delete) or import an SVG.</li>"
      "<li><b>Lay them out.</b> Manual Layout in the toolbar. <i>Place</i>: press where the curve goes and "
      "drag to size it. <i>Select / Move</i>: drag a curve, it stays where you let go. <i>Extrude</i>, "
      "<i>Rotate</i>, <i>Scale</i>, <i>Connect</i> (a point on each of two curves), <i>Pin</i>. "
      "<b>Delete</b> removes the selected curve, <b>L</b> locks it, <b>Esc</b> clears the selection. The "
      "curves relax live on the surface.</li>"
      "<li><b>Find the weak spots.</b> Analysis dock &gt; Run: the heatmap shows where the network bends "
      "most easily; click a weak spot to look at it, Connect Weak Spot to strengthen it. Keep as A, edit, "
      "Run again and Compare A / B.</li>"
      "<li><b>Print.</b> File &gt; Export for Printing (<b>Ctrl+E</b>): STL or 3MF at the printed size, with "
      "a report of loose parts and near misses in the Print dock.</li>"
      "<li><b>Keep it.</b> File &gt; Save (<b>Ctrl+S</b>). Undo (<b>Ctrl+Z</b>) and redo "
      "(<b>Ctrl+Shift+Z</b>) go back through every step; a crash is recovered on the next start.</li>"
      "</ol>"
      "<h3>View</h3>"
      "<p>Left drag on the background (Alt+left anywhere): orbit; middle drag or Shift+left: pan; wheel: zoom. <b>Ctrl+R</b> resets the camera, "
      "<b>Ctrl+W</b> shows the control mesh, <b>Ctrl+Shift+P</b> saves a screenshot; View &gt; Reset Layout "
      "puts the docks back.</p>");
}

QDialog* makeQuickStartDialog(QWidget* parent) {
  auto* dialog = new QDialog(parent);
  dialog->setObjectName("quickStartDialog");
  dialog->setWindowTitle(QObject::tr("Quick Start"));
  auto* layout = new QVBoxLayout(dialog);
  auto* text = new QTextBrowser(dialog);
  text->setObjectName("quickStartText");
  text->setHtml(quickStartText());
  layout->addWidget(text);
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Close, dialog);
  QObject::connect(buttons, &QDialogButtonBox::rejected, dialog, &QDialog::reject);  // Esc rejects too
  layout->addWidget(buttons);
  dialog->resize(620, 640);
  return dialog;
}

void showAboutDialog(QWidget* parent, const QString& version) {
  QMessageBox::about(parent, QObject::tr("About Curvework"),
                     QObject::tr("<h3>Curvework %1</h3>"
                                 "<p>Design ornamental curve networks on surfaces, check that they are "
                                 "structurally sound, and export them for 3D printing.</p>"
                                 "<p>Built on Qt, VTK, Eigen, OpenSubdiv, OpenMesh, CGAL, Spectra, OpenVDB and "
                                 "lib3MF.</p>")
                         .arg(version));
}

}  // namespace cw::app
