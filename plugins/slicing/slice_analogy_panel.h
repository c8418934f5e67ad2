#pragma once
#include <QWidget>

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QProgressBar;
class QPushButton;
class QSpinBox;
class QToolButton;

namespace cw::plugins {

class SliceAnalogyMode;

/** The Slice Analogies mode's panel: up to two slice families (parallel or rotating planes,
 *  or a silhouette; an axis; a count), the refinement level, the example pair from the curve
 *  library (with the shipped pairs one click away), the example's length and the radius of
 *  influence, the region brush, and Preview, Apply and Cancel with progress. */
class SliceAnalogyPanel : public QWidget {
  Q_OBJECT
public:
  explicit SliceAnalogyPanel(SliceAnalogyMode& mode, QWidget* parent = nullptr);
  /** Reloads what is shown from the mode and its document. */
  void refresh();

private:
  struct FamilyRow {
    QCheckBox* enabled = nullptr;
    QComboBox* kind = nullptr;
    QComboBox* axis = nullptr;
    QSpinBox* count = nullptr;
  };
  QWidget* buildSlicesBox();
  QWidget* buildExampleBox();
  QWidget* buildRegionBox();
  QWidget* buildRunBox();
  FamilyRow familyRow(const QString& prefix, bool optional);
  void refreshLibrary();
  void storeSettings();

  SliceAnalogyMode& mode_;
  FamilyRow first_, second_;
  QSpinBox* level_;
  QComboBox* exampleA_;
  QComboBox* exampleAPrime_;
  QDoubleSpinBox* length_;
  QDoubleSpinBox* radius_;
  QCheckBox* keepSide_;
  QToolButton* paint_;
  QToolButton* erase_;
  QDoubleSpinBox* brush_;
  QPushButton* preview_;
  QPushButton* apply_;
  QPushButton* cancel_;
  QProgressBar* progress_;
  QLabel* summary_;
  bool loading_ = false;
};

}  // namespace cw::plugins
