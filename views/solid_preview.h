#pragma once
#include <memory>

namespace cw::core { struct SolidMesh; }

namespace cw::views {

/** A printable solid ready to draw. Building it copies every triangle into VTK's arrays and
 *  computes smooth normals, which takes a noticeable moment for millions of triangles, so it is
 *  built where the solid is made (a worker thread); the view then only swaps it in. */
class SolidPreview {
public:
  /** The solid with its vertices multiplied by `scale` (millimetres to model units, so it lies
   *  over the surface it was made on). Safe to call from any thread. */
  static std::shared_ptr<const SolidPreview> make(const core::SolidMesh& mesh, double scale);
  ~SolidPreview();
  std::size_t triangleCount() const;

  struct Data;  ///< VTK's, internal to views/
  const Data& data() const { return *d_; }

private:
  SolidPreview();
  std::unique_ptr<Data> d_;
};

}  // namespace cw::views
