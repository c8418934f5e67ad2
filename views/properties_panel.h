#pragma once
#include "core/project/project.h"

#include <QWidget>

class QDoubleSpinBox;
class QLabel;
class QSpinBox;

namespace cw::views {

/** The Properties dock: what the surface is, and the project parameters as editable fields.
 *  It shows plain data and reports edits; app/ turns edits into undoable commands. */
class PropertiesPanel : public QWidget {
  Q_OBJECT
public:
  explicit PropertiesPanel(QWidget* parent = nullptr);
  void setMeshSummary(const QString& text);
  void setParameters(const core::ProjectParameters& p);
  core::ProjectParameters parameters() const;

signals:
  void parametersEdited(const core::ProjectParameters& p);

private:
  QLabel* summary_;
  QDoubleSpinBox* rodRadius_;
  QDoubleSpinBox* modelSize_;
  QSpinBox* level_;
  bool updating_ = false;
};

}  // namespace cw::views
