#include "core/surface/heat_geodesics.h"

#include "core/util/input_error.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <numeric>
#include <thread>

namespace cw::core {

/** One source with its targets, located in the tessellation. */
struct HeatGeodesics::Query {
  int piece = 0;                            ///< the connected piece of the surface it lies on
  int source = 0;                           ///< snapped tessellation vertex, local to the piece
  std::vector<std::array<int, 3>> corners;  ///< each target's tessellation triangle, local
  std::vector<Eigen::Vector3d> weights;     ///< and its barycentric weights there
};

HeatGeodesics::HeatGeodesics(const LimitSurface& surface, int level)
    : surface_(&surface), tessellation_(surface.tessellate(level)), intrinsic_(intrinsicDelaunay(tessellation_)) {
  timeStep_ = intrinsic_.meanEdgeLength * intrinsic_.meanEdgeLength;
  std::vector<int> faces(intrinsic_.triangles.size()), everyVertex(static_cast<std::size_t>(intrinsic_.vertexCount));
  std::iota(faces.begin(), faces.end(), 0);
  std::iota(everyVertex.begin(), everyVertex.end(), 0);
  pieceOf_.assign(everyVertex.size(), -1);
  for (const HeatPiece& piece : HeatSystem::pieces(intrinsic_, faces, everyVertex)) {
    for (int v : piece.vertices) pieceOf_[static_cast<std::size_t>(v)] = static_cast<int>(pieces_.size());
    pieces_.push_back(std::make_unique<HeatSystem>(intrinsic_, timeStep_, piece));
  }
}

HeatGeodesics::~HeatGeodesics() = default;

std::vector<HeatGeodesics::Query> HeatGeodesics::locate(std::span<const SurfacePoint> sources,
                                                        const std::vector<std::vector<SurfacePoint>>& targets) const {
  const LimitTessellation& t = tessellation_;
  std::vector<Query> queries(sources.size());
  for (std::size_t i = 0; i < sources.size(); ++i) {
    Query& q = queries[i];
    const auto [tri, bary] = t.locate(surface_->checkedPoint(sources[i]));
    int corner = 0;
    bary.maxCoeff(&corner);
    const int vertex = t.triangles(tri, corner);
    q.piece = pieceOf_[static_cast<std::size_t>(vertex)];
    if (q.piece < 0) throw InputError("geodesic distance: a source lies on no triangle of the tessellation");
    const HeatSystem& system = *pieces_[static_cast<std::size_t>(q.piece)];
    q.source = system.local(vertex);
    for (const SurfacePoint& p : targets[i]) {
      const auto [ttri, w] = t.locate(surface_->checkedPoint(p));
      std::array<int, 3> c{};
      for (int k = 0; k < 3; ++k) {
        c[static_cast<std::size_t>(k)] = system.local(t.triangles(ttri, k));
        if (c[static_cast<std::size_t>(k)] < 0)
          throw InputError("geodesic distance: a target is not connected to its source on the surface");
      }
      q.corners.push_back(c);
      q.weights.push_back(w);
    }
  }
  return queries;
}

void HeatGeodesics::solveBlock(const std::vector<Query>& queries, std::span<const int> block,
                               HeatSystem::Scratch& scratch, std::vector<std::vector<double>>& out) const {
  const HeatSystem& system = *pieces_[static_cast<std::size_t>(queries[static_cast<std::size_t>(block.front())].piece)];
  std::vector<int> sources, wanted;
  for (int q : block) {
    const Query& query = queries[static_cast<std::size_t>(q)];
    sources.push_back(query.source);
    wanted.push_back(query.source);
    for (const auto& c : query.corners) wanted.insert(wanted.end(), c.begin(), c.end());
  }
  std::sort(wanted.begin(), wanted.end());
  wanted.erase(std::unique(wanted.begin(), wanted.end()), wanted.end());
  const HeatSystem::RowMajorMatrix& phi = system.potentials(sources, wanted, scratch);
  for (std::size_t j = 0; j < block.size(); ++j) {
    const Query& q = queries[static_cast<std::size_t>(block[j])];
    const Eigen::Index col = static_cast<Eigen::Index>(j);
    const double own = phi(q.source, col);
    std::vector<double>& d = out[static_cast<std::size_t>(block[j])];
    d.clear();
    for (std::size_t k = 0; k < q.corners.size(); ++k) {
      double x = 0;
      for (int c = 0; c < 3; ++c) x += q.weights[k][c] * HeatSystem::distance(phi(q.corners[k][static_cast<std::size_t>(c)], col), own);
      d.push_back(x);
    }
  }
}

std::vector<std::vector<double>> HeatGeodesics::distancesFromEach(std::span<const SurfacePoint> sources,
                                                                  const std::vector<std::vector<SurfacePoint>>& targets,
                                                                  int threads,
                                                                  const std::function<bool(double)>& progress) const {
  if (targets.size() != sources.size()) throw InputError("geodesic distance: one target list per source is needed");
  if (threads < 1) throw InputError("geodesic distance: the thread count must be at least 1");
  const std::vector<Query> queries = locate(sources, targets);
  // Blocks of sources on one piece, in order: the split, and so the result, is the threads'.
  std::vector<std::vector<int>> blocks;
  for (std::size_t p = 0; p < pieces_.size(); ++p) {
    std::vector<int> members;
    for (std::size_t i = 0; i < queries.size(); ++i)
      if (queries[i].piece == static_cast<int>(p) && !queries[i].corners.empty()) members.push_back(static_cast<int>(i));
    for (std::size_t b = 0; b < members.size(); b += kBlock)
      blocks.emplace_back(members.begin() + static_cast<long>(b),
                          members.begin() + static_cast<long>(std::min(members.size(), b + kBlock)));
  }
  std::vector<std::vector<double>> out(sources.size());
  std::atomic<std::size_t> next{0}, done{0};
  std::atomic<bool> stop{false};
  bool cancelled = false;  // written by the reporting thread only
  std::mutex mutex;
  std::exception_ptr error;
  auto worker = [&](bool reports) {
    try {
      HeatSystem::Scratch scratch;  // one per thread, reused by its blocks
      for (std::size_t i; !stop && (i = next++) < blocks.size();) {
        const double share = static_cast<double>(done) / static_cast<double>(std::max<std::size_t>(1, queries.size()));
        if (reports && progress && !progress(share)) {
          cancelled = stop = true;
          break;
        }
        solveBlock(queries, blocks[i], scratch, out);
        done += blocks[i].size();
      }
    } catch (...) {
      std::lock_guard lock(mutex);
      if (!error) error = std::current_exception();
      stop = true;
    }
  };
  threads = std::clamp(threads, 1, std::max(1, static_cast<int>(blocks.size())));
  std::vector<std::thread> helpers;
  for (int k = 1; k < threads; ++k) helpers.emplace_back(worker, false);
  worker(true);
  for (std::thread& h : helpers) h.join();
  if (error) std::rethrow_exception(error);
  if (cancelled) return {};
  return out;
}

}  // namespace cw::core
