#pragma once
#include "core/analogy/curve_analogy.h"
#include "core/library/curve_library.h"

#include <QDialog>

class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QSpinBox;

namespace cw::views {

/** The curve library's analogy tool (Curve Analogies, seed paper 002_*, section 3): pick the
 *  example pair A, A' and the curve B from the library (any of them drawn in the 2D editor);
 *  B' is made as a new library curve. The spacing, neighbourhood width and coherence are the
 *  algorithm's options. */
class AnalogyDialog : public QDialog {
  Q_OBJECT
public:
  /** `current`: the curve selected in the library, proposed as B. */
  AnalogyDialog(const core::CurveLibrary& library, int current, QWidget* parent = nullptr);
  int exampleA() const;
  int exampleAPrime() const;
  int target() const;
  core::AnalogyOptions options() const;

private:
  void checkChoice();

  const core::CurveLibrary& library_;
  QComboBox* a_ = nullptr;
  QComboBox* aPrime_ = nullptr;
  QComboBox* b_ = nullptr;
  QDoubleSpinBox* spacing_ = nullptr;
  QSpinBox* width_ = nullptr;
  QDoubleSpinBox* kappa_ = nullptr;
  QLabel* problem_ = nullptr;
};

}  // namespace cw::views
