#pragma once
#include <Eigen/Core>
#include <QString>
#include <QWidget>
#include <vector>

class QCheckBox;
class QLabel;
class QListWidget;
class QProgressBar;
class QPushButton;

namespace cw::views {

/** A place in the printability report the designer can look at: a loose part or a near miss. */
struct PrintIssueRow {
  QString text;
  Eigen::Vector3d location = Eigen::Vector3d::Zero();  ///< model units, for the 3D view
  double radius = 0.0;                                 ///< a neighbourhood to frame, model units
  bool warning = true;
};

/** The figures of a finished export, as the panel shows them. */
struct PrintReportRows {
  QString file;
  QString summary;  ///< size, volume, triangles, parts, rod diameter
  std::vector<QString> warnings;
  std::vector<PrintIssueRow> issues;  ///< loose parts first, then near misses (closest first)
};

/** The Print dock: the export's progress and Cancel, its printability report, and the switch
 *  between the solid and the network in the 3D view. It only shows; the app exports. */
class PrintPanel : public QWidget {
  Q_OBJECT
public:
  explicit PrintPanel(QWidget* parent = nullptr);
  void setRunning(bool running);
  bool running() const { return running_; }
  void setProgress(double fraction);
  void setStatus(const QString& text);
  void setReport(const PrintReportRows& rows);
  void clearReport();
  void setSolidShown(bool shown);
  bool solidShown() const;

  // For tests and wiring.
  QListWidget* issueList() const { return issues_; }
  QPushButton* cancelButton() const { return cancel_; }
  QPushButton* exportButton() const { return export_; }
  QCheckBox* showSolidBox() const { return showSolid_; }
  QLabel* statusLabel() const { return status_; }
  QLabel* summaryLabel() const { return summary_; }

signals:
  void exportRequested();
  void cancelRequested();
  void showSolidToggled(bool shown);
  void issueActivated(int index);

private:
  bool running_ = false;
  QLabel* status_ = nullptr;
  QProgressBar* progress_ = nullptr;
  QPushButton* export_ = nullptr;
  QPushButton* cancel_ = nullptr;
  QCheckBox* showSolid_ = nullptr;
  QLabel* summary_ = nullptr;
  QListWidget* warnings_ = nullptr;
  QListWidget* issues_ = nullptr;
};

}  // namespace cw::views
