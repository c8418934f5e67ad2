# Precompiled headers: the standard library, Eigen, nlohmann-json, GoogleTest and Qt are parsed
# once per target group instead of once per source file. Parsing them took 3 to 5 s of each
# file's 5 to 40 s compile on the 2-core build machine; a clean build compiles about a fifth less
# (figures in docs/benchmarks.md, "Build time").
#
# A file compiled against a header it could not use (other flags) falls back to reading the header
# text, so a group mismatch costs time, never correctness; -Winvalid-pch says when it happens.
# Off by default under the sanitizers: those builds are not the ones kept short, and they are
# compared with the sanitizer runs before the headers (docs/hardening.md).
if(CURVEWORK_SANITIZE)
  set(_cw_pch_default OFF)
else()
  set(_cw_pch_default ON)
endif()
option(CURVEWORK_PCH "Precompile the heavy third-party headers" ${_cw_pch_default})

set(CURVEWORK_PCH_STD
  <algorithm> <array> <atomic> <cmath> <cstdint> <filesystem> <functional> <limits> <map>
  <memory> <numeric> <optional> <set> <span> <sstream> <string> <unordered_map> <utility> <vector>)
set(CURVEWORK_PCH_EIGEN <Eigen/Core> <Eigen/Geometry> <Eigen/SparseCore>)
set(CURVEWORK_PCH_CORE ${CURVEWORK_PCH_STD} ${CURVEWORK_PCH_EIGEN} <nlohmann/json.hpp>)
set(CURVEWORK_PCH_CORE_TESTS ${CURVEWORK_PCH_CORE} <gtest/gtest.h> <gmock/gmock.h> <random>)
set(CURVEWORK_PCH_QT_CORE ${CURVEWORK_PCH_STD} ${CURVEWORK_PCH_EIGEN}
  <QObject> <QString> <QStringList> <QVariant> <QTimer> <QFileInfo> <QJsonDocument> <QJsonObject>
  <QJsonArray> <QUndoStack> <QUndoCommand>)
set(CURVEWORK_PCH_QT_WIDGETS ${CURVEWORK_PCH_QT_CORE}
  <QWidget> <QLabel> <QPushButton> <QToolButton> <QComboBox> <QCheckBox> <QSpinBox>
  <QDoubleSpinBox> <QVBoxLayout> <QHBoxLayout> <QFormLayout> <QGroupBox> <QListWidget>
  <QDialogButtonBox> <QPainter> <QMouseEvent> <QApplication> <QMainWindow> <QDockWidget>)

# curvework_precompile(TARGET HEADERS...): TARGET builds its own precompiled header of HEADERS.
function(curvework_precompile target)
  if(CURVEWORK_PCH)
    target_precompile_headers(${target} PRIVATE ${ARGN})
  endif()
endfunction()

# curvework_precompile_like(TARGET OWNER): TARGET uses OWNER's precompiled header (the same flags).
function(curvework_precompile_like target owner)
  if(CURVEWORK_PCH)
    target_precompile_headers(${target} REUSE_FROM ${owner})
  endif()
endfunction()

# curvework_share_test_pch(TARGET GROUP HEADERS...): the first target of GROUP (a global property
# name) builds the header of HEADERS, the later ones reuse it. The first must have the smallest set
# of macros of its group: GCC refuses a header built with a macro its user does not define.
function(curvework_share_test_pch target group)
  get_property(owner GLOBAL PROPERTY ${group})
  if(owner)
    curvework_precompile_like(${target} ${owner})
  else()
    set_property(GLOBAL PROPERTY ${group} ${target})
    curvework_precompile(${target} ${ARGN})
  endif()
endfunction()
