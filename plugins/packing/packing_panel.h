#pragma once
#include <QWidget>

class QButtonGroup;
class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QListWidget;
class QPushButton;
class QSpinBox;

namespace cw::plugins {

class PackingMode;

/** The Deformable Packing mode's panel: the curves to pack (a weighted mix of library curves),
 *  the count and seed, the orientation, the sizing brush (paint, smooth, fill, clear), the stop
 *  criterion, and Seed, Grow / Resume, Pause and Connect touching curves. */
class PackingPanel : public QWidget {
  Q_OBJECT
public:
  explicit PackingPanel(PackingMode& mode, QWidget* parent = nullptr);
  /** Reloads what is shown from the mode and its document. */
  void refresh();

private:
  QWidget* buildCurvesBox();
  QWidget* buildSizingBox();
  QWidget* buildGrowthBox();
  void refreshLibrary();
  void storeSettings();

  PackingMode& mode_;
  QListWidget* mix_;
  QDoubleSpinBox* weight_;
  QSpinBox* count_;
  QDoubleSpinBox* density_;
  QDoubleSpinBox* coverage_;
  QSpinBox* seed_;
  QComboBox* orientation_;
  QCheckBox* useSizing_;
  QButtonGroup* brush_;
  QDoubleSpinBox* radius_;
  QDoubleSpinBox* value_;
  QDoubleSpinBox* falloff_;
  QDoubleSpinBox* until_;
  QSpinBox* maxIterations_;
  QPushButton* seedButton_;
  QPushButton* growButton_;
  QPushButton* pauseButton_;
  QPushButton* connectButton_;
  QLabel* progress_;
  bool updating_ = false;
};

}  // namespace cw::plugins
