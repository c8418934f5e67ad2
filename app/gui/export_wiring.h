#pragma once
#include "views/export_dialog.h"
#include "views/print_panel.h"

#include <QObject>
#include <atomic>
#include <memory>
#include <optional>
#include <thread>

class QWidget;

namespace cw::commands { class Document; }
namespace cw::core { struct FabricationOptions; struct PrintabilityReport; }
namespace cw::views { class SurfaceView; }

namespace cw::app {

/** The fabrication options an export dialog's settings stand for. */
core::FabricationOptions fabricationOptionsFor(const views::ExportSettings& settings);

/** The report as the Print dock lists it; locations in model units. */
views::PrintReportRows printReportRows(const core::PrintabilityReport& report, const QString& file);

/** Connects File > Export for Printing and the Print dock to the document: the export takes a
 *  copy of the network, surface and parameters, builds, checks and writes the solid on a worker
 *  thread (the file appears only when all of it succeeded), and hands back the report and a
 *  prepared preview, which the 3D view then shows instead of the network. Cancel, or a new
 *  document, stops the worker at its next progress report and leaves no file. */
class ExportWiring : public QObject {
  Q_OBJECT
public:
  ExportWiring(commands::Document& doc, views::PrintPanel& panel, views::SurfaceView& view, QWidget* dialogParent,
               QObject* parent = nullptr);
  ~ExportWiring() override;

  /** The dialog's starting values: the last export's, or the document's size and rod radius. */
  views::ExportSettings defaultSettings() const;
  /** Asks for the settings in the Export for Printing dialog, then starts. */
  void openDialog();
  /** Starts an export in the background; false (with the reason in the panel) when there is
   *  nothing to export. */
  bool start(const views::ExportSettings& settings);
  void cancel();
  bool running() const { return worker_.joinable(); }

signals:
  /** An export began (the Print dock shows its progress). */
  void exportStarted();
  /** An export ended: `written` is false when it was cancelled or failed. */
  void exportEnded(bool written, const QString& message);

private:
  void stopWorker();
  void showSolid(bool shown);

  commands::Document& doc_;
  views::PrintPanel& panel_;
  views::SurfaceView& view_;
  QWidget* dialogParent_ = nullptr;
  std::optional<views::ExportSettings> last_;
  std::thread worker_;
  std::shared_ptr<std::atomic<bool>> cancel_;
  int run_ = 0;  ///< results of an older run are dropped
  std::vector<views::PrintIssueRow> issues_;
};

}  // namespace cw::app
