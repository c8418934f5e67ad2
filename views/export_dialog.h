#pragma once
#include <QDialog>
#include <QString>

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QLineEdit;

namespace cw::views {

/** What the designer asks of an export for printing; lengths in mm. */
struct ExportSettings {
  QString path;                  ///< its extension names the format
  double sizeMm = 100.0;         ///< printed bounding-box diagonal of the surface
  double rodRadiusMm = 0.5;
  double voxelsPerRadius = 5.0;  ///< resolution: voxel = radius / this
  double minFeatureMm = 0.8;
  double gapMm = 0.5;
  bool mainPartOnly = false;
};

/** File > Export for Printing: file and format, printed size, rod radius and resolution. */
class ExportDialog : public QDialog {
  Q_OBJECT
public:
  explicit ExportDialog(QWidget* parent = nullptr);
  void setSettings(const ExportSettings& s);
  ExportSettings settings() const;

  // For tests.
  QLineEdit* pathEdit() const { return path_; }
  QComboBox* formatBox() const { return format_; }
  QComboBox* resolutionBox() const { return resolution_; }

private:
  void browse();
  void followFormat();

  QLineEdit* path_ = nullptr;
  QComboBox* format_ = nullptr;
  QComboBox* resolution_ = nullptr;
  QDoubleSpinBox* size_ = nullptr;
  QDoubleSpinBox* radius_ = nullptr;
  QDoubleSpinBox* minFeature_ = nullptr;
  QDoubleSpinBox* gap_ = nullptr;
  QCheckBox* mainPart_ = nullptr;
};

}  // namespace cw::views
