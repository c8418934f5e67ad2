#pragma once
// Helpers shared by the GUI tests: networks on the bundled icosphere, image comparison and
// screenshots (saved under the build's test-screenshots folder, to be looked at).
#include "core/solver/network.h"
#include "core/surface/limit_surface.h"
#include "views/surface_view.h"

#include <QDebug>
#include <QDir>
#include <QElapsedTimer>
#include <QImage>
#include <QScreen>
#include <QTest>
#include <QWidget>

#include <Eigen/Geometry>
#include <cmath>
#include <functional>

namespace cw::test {

/** The child of `parent` with this object name (a warning names it when there is none). */
template <class T>
T* child(QObject& parent, const char* name) {
  T* c = parent.findChild<T*>(name);
  if (!c) qWarning() << "no" << name;
  return c;
}

/** Lets the event loop run until `done` (or `ms` pass); whether it is done. */
inline bool waitFor(const std::function<bool()>& done, int ms) {
  QElapsedTimer t;
  t.start();
  while (!done() && t.elapsed() < ms) QTest::qWait(20);
  return done();
}

/** A circle of n vertices about `axis` (cone half angle `angle`), pulled onto the surface. */
inline core::EmbeddedCurve circleOn(const core::LimitSurface& s, const Eigen::Vector3d& axis, double angle, int n) {
  const Eigen::Vector3d c = axis.normalized(), u = c.unitOrthogonal(), v = c.cross(u);
  core::EmbeddedCurve curve;
  std::vector<Eigen::Vector2d> flat;
  const double radius = s.position(s.closestPoint(c).point).norm();  // of the sphere-like surface
  const double r = radius * std::sin(angle);
  for (int i = 0; i < n; ++i) {
    const double a = 2.0 * M_PI * i / n;
    const Eigen::Vector3d d = std::cos(angle) * c + std::sin(angle) * (std::cos(a) * u + std::sin(a) * v);
    curve.points.push_back(s.closestPoint(radius * d).point);
    flat.emplace_back(r * std::cos(a), r * std::sin(a));
  }
  curve.rest = core::makeRestShape(flat, true);
  curve.targetScale = 1.0;  // as placed in the GUI: without a target a curve may shrink freely
  return curve;
}

/** The vertex of `curve` farthest along `dir` (seen from the centre). */
inline int nearestVertex(const core::LimitSurface& s, const core::Network& net, int curve, const Eigen::Vector3d& dir) {
  int best = 0;
  const auto& pts = net.curve(curve).points;
  for (int i = 0; i < static_cast<int>(pts.size()); ++i)
    if (s.position(pts[i]).normalized().dot(dir) > s.position(pts[best]).normalized().dot(dir)) best = i;
  return best;
}

/** Two circles side by side, connected where they meet. */
inline core::Network twoCircles(const core::LimitSurface& s) {
  core::Network net(s.faceCount());
  const Eigen::Vector3d c0(1, 0, 0), c1(std::cos(0.6), std::sin(0.6), 0);
  net.addCurve(circleOn(s, c0, 0.3, 48));
  net.addCurve(circleOn(s, c1, 0.3, 48));
  net.addConnection({0, net.curve(0).rest.arcLength[nearestVertex(s, net, 0, c1)], 1,
                     net.curve(1).rest.arcLength[nearestVertex(s, net, 1, c0)]});
  return net;
}

/** Pixels that differ noticeably between two images of the same size. */
inline int differingPixels(const QImage& a, const QImage& b) {
  if (a.size() != b.size()) return a.width() * a.height();
  int n = 0;
  for (int y = 0; y < a.height(); ++y)
    for (int x = 0; x < a.width(); ++x) {
      const QColor p = a.pixelColor(x, y), q = b.pixelColor(x, y);
      if (std::abs(p.red() - q.red()) + std::abs(p.green() - q.green()) + std::abs(p.blue() - q.blue()) > 30) ++n;
    }
  return n;
}

/** A widget's pixels as the X server has them (a SurfaceView's native GL window included, which
 *  QWidget::grab leaves out). */
inline QImage onScreen(QWidget& w) {
  QTest::qWait(50);  // the last swap reaches the server
  const QPoint at = w.mapToGlobal(QPoint(0, 0));
  return w.screen()->grabWindow(0, at.x(), at.y(), w.width(), w.height()).toImage().convertToFormat(QImage::Format_RGB32);
}

inline void saveShot(const QImage& image, const QString& name) {
  QDir().mkpath(CURVEWORK_SCREENSHOT_DIR);
  image.save(QStringLiteral(CURVEWORK_SCREENSHOT_DIR "/") + name);
}

inline void saveShot(QWidget& w, const QString& name) {
  QTest::qWait(50);
  saveShot(views::grabWidget(w), name);
}

}  // namespace cw::test
