#pragma once
#include <QApplication>
#include <QProxyStyle>

namespace cw::views {

/** The platform style with the few behaviours a CAD user expects changed. */
class WorkstationStyle : public QProxyStyle {
public:
  using QProxyStyle::QProxyStyle;
  int styleHint(StyleHint hint, const QStyleOption* option, const QWidget* widget,
                QStyleHintReturn* data) const override {
    // A combo box's choices drop down below it, as a list: Fusion opens them as a menu over
    // the box with the current item on top of it, hiding what the box said.
    if (hint == SH_ComboBox_Popup) return 0;
    return QProxyStyle::styleHint(hint, option, widget, data);
  }
};

/** Makes WorkstationStyle the application's style, once. */
inline void installWorkstationStyle() {
  if (!dynamic_cast<WorkstationStyle*>(QApplication::style())) QApplication::setStyle(new WorkstationStyle);
}

}  // namespace cw::views
