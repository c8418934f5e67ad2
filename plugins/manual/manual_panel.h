#pragma once
#include <QWidget>

class QButtonGroup;
class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QListWidget;
class QPushButton;

namespace cw::plugins {

class ManualMode;

/** The Manual Layout mode's properties panel: the tool, the library curve to place, the
 *  edit neighbourhood, the selected curve (scale, lock, pins) and its connections (angle,
 *  sliding), and the solver's pace. */
class ManualPanel : public QWidget {
  Q_OBJECT
public:
  explicit ManualPanel(ManualMode& mode, QWidget* parent = nullptr);
  /** Reloads everything shown from the mode and its document. */
  void refresh();

private:
  // The panel's group boxes, built by the constructor in this order.
  QWidget* buildToolBox();
  QWidget* buildPlaceBox();
  QWidget* buildCurveBox();
  QWidget* buildConnectionBox();
  void refreshLibrary();
  void refreshSelection();
  void refreshInfo();
  int selectedConnection() const;

  ManualMode& mode_;
  QButtonGroup* tools_;
  QComboBox* libraryCurve_;
  QDoubleSpinBox* neighbourhood_;
  QLabel* curveInfo_;
  QDoubleSpinBox* targetScale_;
  QCheckBox* locked_;
  QPushButton* deleteCurve_;
  QPushButton* removePins_;
  QListWidget* connections_;
  QDoubleSpinBox* angle_;
  QCheckBox* freeAngle_;
  QCheckBox* slideA_;
  QCheckBox* slideB_;
  QPushButton* removeConnection_;
  QLabel* solver_;
  bool updating_ = false;
  bool connectedToLibrary_ = false;
};

}  // namespace cw::plugins
