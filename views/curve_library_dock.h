#pragma once
#include "core/library/curve_library.h"

#include <QIcon>
#include <QPointF>
#include "core/analogy/curve_analogy.h"

#include <QWidget>

class QCheckBox;
class QComboBox;
class QListWidget;
class QListWidgetItem;
class QSpinBox;
class QToolButton;
class QVBoxLayout;

namespace cw::views {

class CurveCanvas;

/** A thumbnail of a curve: its spline fitted into `size` pixels (dark on transparent). */
QIcon curveThumbnail(const core::LibraryCurve& curve, int size = 48);

/** The Curve Library dock: the list of the library's curves with thumbnails, the selected
 *  curve's settings (open/closed, spline type, sample count) and the 2D canvas to edit it.
 *  It shows plain data (setLibrary, updateCurve) and reports every edit as a signal; app/
 *  turns them into undoable document commands and feeds the result back. */
class CurveLibraryDock : public QWidget {
  Q_OBJECT
public:
  explicit CurveLibraryDock(QWidget* parent = nullptr);

  /** Shows a whole library; keeps the current row when it still exists. */
  void setLibrary(const core::CurveLibrary& library);
  /** One curve's content changed. */
  void updateCurve(int index, const core::LibraryCurve& curve);
  int currentCurve() const;
  void setCurrentCurve(int index);
  const core::CurveLibrary& library() const { return library_; }

  CurveCanvas* canvas() const { return canvas_; }
  QListWidget* curveList() const { return list_; }

signals:
  void currentCurveChanged(int index);
  void newCurveRequested();
  void presetRequested(const QString& presetName);
  /** A shipped analogy example pair (core::analogyExampleNames()). */
  void analogyExampleRequested(const QString& name);
  /** B' of curve b by the pair a : aPrime, as a new curve (the Analogy dialog's choice). */
  void analogyRequested(int a, int aPrime, int b, const cw::core::AnalogyOptions& options);
  void duplicateRequested(int index);
  void renameRequested(int index, const QString& name);
  void deleteRequested(int index);
  void moveRequested(int from, int to);
  void closedToggled(int index, bool closed);
  void splineTypeChanged(int index, core::SplineType type);
  void sampleCountChanged(int index, int count);
  void importSvgRequested(const QString& path);
  void exportSvgRequested(int index, const QString& path);
  void importLibraryRequested(const QString& path);
  void exportLibraryRequested(const QString& path);
  // The canvas's edits, in curve coordinates.
  void controlPointAdded(int curve, QPointF position);
  void controlPointInserted(int curve, int index, QPointF position);
  void controlPointMoved(int curve, int index, QPointF position, int dragSerial);
  void controlPointDeleted(int curve, int index);

private:
  void buildToolbar(QVBoxLayout* layout);
  QToolButton* buildAddButton();
  QToolButton* buildAnalogyButton();
  /** The selected curve's settings row, view toggles and canvas. */
  QWidget* buildEditor(QWidget* parent);
  void showCurrent();
  void refreshItem(int index);
  void refreshSettings();

  core::CurveLibrary library_;
  QListWidget* list_ = nullptr;
  CurveCanvas* canvas_ = nullptr;
  QCheckBox* closed_ = nullptr;
  QComboBox* spline_ = nullptr;
  QSpinBox* samples_ = nullptr;
  QToolButton* duplicate_ = nullptr;
  QToolButton* rename_ = nullptr;
  QToolButton* delete_ = nullptr;
  QToolButton* up_ = nullptr;
  QToolButton* down_ = nullptr;
  QToolButton* exportMenu_ = nullptr;
  bool updating_ = false;
};

}  // namespace cw::views
