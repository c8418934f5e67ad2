#include "core/solver/assembly.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <numeric>
#include <stdexcept>

namespace cw::core {
namespace {

using Mat32 = Eigen::Matrix<double, 3, 2>;

// [g . x_uu, g . x_uv; g . x_uv, g . x_vv]: the surface's second derivatives weighted by dE/dx.
Eigen::Matrix2d exactSurfaceTerm(const Eigen::Vector3d& g, const VertexFrame& f) {
  const double uv = g.dot(f.xuv);
  Eigen::Matrix2d S;
  S << g.dot(f.xuu), uv, uv, g.dot(f.xvv);
  return S;
}

}  // namespace

Eigen::Matrix2d HessianAssembler::surfaceTerm(int vertex, const Eigen::Vector3d& g, const VertexFrame& f) {
  if (model_ != HessianModel::ProjectedSurface) return exactSurfaceTerm(g, f);
  surfaceGradient_[vertex] += g;  // lanes touch disjoint DOFs, so disjoint free vertices
  return Eigen::Matrix2d::Zero();
}

void HessianAssembler::addProjectedSurfaceTerms() {
  for (std::size_t v = 0; v < surfaceGradient_.size(); ++v) {
    const int dof = layout_->vertexDof[v];
    if (dof < 0) continue;
    const Eigen::Matrix2d S = exactSurfaceTerm(surfaceGradient_[v], (*frames_)[v]);
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig;
    eig.computeDirect(S);  // closed form for 2 x 2, not the iterative QR
    const Eigen::Vector2d kept = eig.eigenvalues().cwiseMax(0.0);
    if (kept.isZero()) continue;
    addBlockTo(dof, dof, eig.eigenvectors() * kept.asDiagonal() * eig.eigenvectors().transpose(), lanes_[0]);
  }
}

void HessianAssembler::begin(const DofLayout& layout, const std::vector<VertexFrame>& frames, HessianModel model) {
  layout_ = &layout;
  frames_ = &frames;
  model_ = model;
  gradient_.setZero(layout.dofCount);
  if (model == HessianModel::ProjectedSurface)
    surfaceGradient_.assign(layout.vertexDof.size(), Eigen::Vector3d::Zero());
  if (matrix_.rows() != layout.dofCount) {
    matrix_.resize(layout.dofCount, layout.dofCount);
    matrix_.makeCompressed();
    for (Lane& l : lanes_) l.cacheValid = false;
  }
  std::fill(matrix_.valuePtr(), matrix_.valuePtr() + matrix_.nonZeros(), 0.0);
  touched_.assign(matrix_.nonZeros(), 0);
  for (Lane& l : lanes_) {
    l.pending.clear();
    if (l.mode == Mode::Record) l.cacheValid = false;  // an assembly abandoned halfway
    l.mode = Mode::Search;
  }
}

void HessianAssembler::setLanes(int count) {
  if (count != lanes()) lanes_.resize(std::max(1, count));
}

void HessianAssembler::beginFixedBlock(int lane) {
  Lane& l = lanes_[lane];
  l.cursor = 0;
  if (l.cacheValid) {
    l.mode = Mode::Replay;
  } else {
    l.mode = Mode::Record;
    l.cache.clear();
    l.recordFailed = false;
  }
}

void HessianAssembler::endFixedBlock(int lane) {
  Lane& l = lanes_[lane];
  if (l.mode == Mode::Record) l.cacheValid = !l.recordFailed;
  if (l.mode == Mode::Replay && l.cursor != l.cache.size()) l.cacheValid = false;
  l.mode = Mode::Search;
}

int HessianAssembler::find(int row, int col) const {
  const int* inner = matrix_.innerIndexPtr();
  const int* begin = inner + matrix_.outerIndexPtr()[col];
  const int* end = inner + matrix_.outerIndexPtr()[col + 1];
  // Rows are sorted and the lower triangle starts at the diagonal, so the diagonal and a
  // vertex's second DOF are found without a search.
  if (row - col < end - begin && begin[row - col] == row) return static_cast<int>(begin + (row - col) - inner);
  const int* it = std::lower_bound(begin, end, row);
  return (it != end && *it == row) ? static_cast<int>(it - inner) : -1;
}

int HessianAssembler::position(int row, int col, Lane& l) {
  if (l.mode == Mode::Replay) {
    if (l.cursor < l.cache.size()) return l.cache[l.cursor++];
    l.cacheValid = false;  // the sequence changed: search from here on
    l.mode = Mode::Search;
  }
  const int k = find(row, col);
  if (l.mode == Mode::Record) {
    l.cache.push_back(k);
    l.recordFailed = l.recordFailed || k < 0;
  }
  return k;
}

void HessianAssembler::addTo(int row, int col, double v, Lane& l) {
  const int k = position(row, col, l);
  if (k >= 0) {
    matrix_.valuePtr()[k] += v;
    touched_[k] = 1;
  } else {
    l.pending.emplace_back(row, col, v);
  }
}

void HessianAssembler::addEntry(int row, int col, double v, int lane) { addTo(row, col, v, lanes_[lane]); }

void HessianAssembler::addBlock(int r, int c, const Eigen::Matrix2d& R, int lane) { addBlockTo(r, c, R, lanes_[lane]); }

void HessianAssembler::addBlockTo(int r, int c, const Eigen::Matrix2d& R, Lane& l) {
  double* val = matrix_.valuePtr();
  const int* inner = matrix_.innerIndexPtr();
  // Column c holds rows r and r + 1 next to each other, and so does column c + 1 (or just row
  // r + 1 of a diagonal block).
  const int k0 = position(r, c, l);
  if (k0 >= 0 && k0 + 1 < matrix_.outerIndexPtr()[c + 1] && inner[k0 + 1] == r + 1) {
    val[k0] += R(0, 0), val[k0 + 1] += R(1, 0);
    touched_[k0] = touched_[k0 + 1] = 1;
  } else {
    if (k0 >= 0) val[k0] += R(0, 0), touched_[k0] = 1;
    else l.pending.emplace_back(r, c, R(0, 0));
    addTo(r + 1, c, R(1, 0), l);
  }
  if (r == c) {
    addTo(r + 1, c + 1, R(1, 1), l);
    return;
  }
  const int k1 = position(r, c + 1, l);
  if (k1 >= 0 && k1 + 1 < matrix_.outerIndexPtr()[c + 2] && inner[k1 + 1] == r + 1) {
    val[k1] += R(0, 1), val[k1 + 1] += R(1, 1);
    touched_[k1] = touched_[k1 + 1] = 1;
  } else {
    if (k1 >= 0) val[k1] += R(0, 1), touched_[k1] = 1;
    else l.pending.emplace_back(r, c + 1, R(0, 1));
    addTo(r + 1, c + 1, R(1, 1), l);
  }
}

void HessianAssembler::addLocal(const Slot* slots, int slotCount, const double* g, const double* H, int n, bool spring,
                                int lane) {
  Lane& L = lanes_[lane];
  // DOF groups: a free vertex (two DOFs, reached through its position slot via J and through its
  // normal slot via N) or a free scalar. Slots of one vertex are merged before scattering.
  struct Part {
    int offset;
    const Mat32* M;
    bool position;
  };
  struct Group {
    int dof;
    bool vertex;
    int parts;
    Part part[2];
    int scalarOffset;
    int vertexId;
  } grp[6];
  int q = 0, offset = 0;
  for (int s = 0; s < slotCount; ++s) {
    const Slot& slot = slots[s];
    if (slot.kind == SlotKind::Scalar) {
      const int dof = layout_->scalarDof[slot.id];
      if (dof >= 0) grp[q++] = {dof, false, 0, {}, offset, -1};
      offset += 1;
      continue;
    }
    const int dof = layout_->vertexDof[slot.id];
    if (dof >= 0) {
      const VertexFrame& f = (*frames_)[slot.id];
      const bool pos = slot.kind == SlotKind::Position;
      const Part part{offset, pos ? &f.J : &f.N, pos};
      int k = 0;
      while (k < q && !(grp[k].vertex && grp[k].dof == dof)) ++k;
      if (k == q) grp[q++] = {dof, true, 0, {}, 0, slot.id};
      grp[k].part[grp[k].parts++] = part;
    }
    offset += 3;
  }
  if (q == 0) return;
  // The surface's second derivatives, (dE/dx) . d2x/dp2, join the vertex's own 2 x 2 block.
  const bool surface = !(spring && springsGaussNewton(model_));
  const Eigen::Map<const Eigen::MatrixXd> Hl(H, n, n);
  for (int a = 0; a < q; ++a) {
    const Group& A = grp[a];
    if (A.vertex) {
      Eigen::Vector2d G = Eigen::Vector2d::Zero();
      for (int i = 0; i < A.parts; ++i)
        G += A.part[i].M->transpose() * Eigen::Map<const Eigen::Vector3d>(g + A.part[i].offset);
      gradient_(A.dof) += G(0);
      gradient_(A.dof + 1) += G(1);
    } else {
      gradient_(A.dof) += g[A.scalarOffset];
    }
    for (int b = 0; b <= a; ++b) {
      const Group& B = grp[b];
      // Lower triangle: the group with the larger DOF gives the rows.
      const bool swap = A.dof < B.dof;
      const Group& R = swap ? B : A;
      const Group& C = swap ? A : B;
      if (R.vertex && C.vertex) {
        Eigen::Matrix2d block = Eigen::Matrix2d::Zero();
        for (int i = 0; i < R.parts; ++i)
          for (int j = 0; j < C.parts; ++j)
            block += R.part[i].M->transpose() * Hl.block<3, 3>(R.part[i].offset, C.part[j].offset) * *C.part[j].M;
        if (a == b && surface)
          for (int i = 0; i < A.parts; ++i)
            if (A.part[i].position)
              block += surfaceTerm(A.vertexId, Eigen::Map<const Eigen::Vector3d>(g + A.part[i].offset),
                                   (*frames_)[A.vertexId]);
        addBlockTo(R.dof, C.dof, block, L);
      } else if (R.vertex) {
        Eigen::Vector2d v = Eigen::Vector2d::Zero();
        for (int i = 0; i < R.parts; ++i) v += R.part[i].M->transpose() * Hl.block<3, 1>(R.part[i].offset, C.scalarOffset);
        addTo(R.dof, C.dof, v(0), L);
        addTo(R.dof + 1, C.dof, v(1), L);
      } else if (C.vertex) {
        Eigen::RowVector2d v = Eigen::RowVector2d::Zero();
        for (int j = 0; j < C.parts; ++j) v += Hl.block<1, 3>(R.scalarOffset, C.part[j].offset) * *C.part[j].M;
        addTo(R.dof, C.dof, v(0), L);
        addTo(R.dof, C.dof + 1, v(1), L);
      } else {
        addTo(R.dof, C.dof, Hl(R.scalarOffset, C.scalarOffset), L);
      }
    }
  }
}

void HessianAssembler::addBending(int a, int m, int b, const energy::Derivatives<9>& d, int lane) {
  Lane& L = lanes_[lane];
  const int da = layout_->vertexDof[a], dm = layout_->vertexDof[m], db = layout_->vertexDof[b];
  if (da < 0 && dm < 0 && db < 0) return;
  const VertexFrame &fa = (*frames_)[a], &fm = (*frames_)[m], &fb = (*frames_)[b];
  using Mat92 = Eigen::Matrix<double, 9, 2>;
  const auto& H = d.hessian;
  const auto ge0 = d.gradient.segment<3>(0), ge1 = d.gradient.segment<3>(3), gn = d.gradient.segment<3>(6);
  // y = Y p with Y = [-J_a J_m 0; 0 -J_m J_b; 0 N_m 0]: first T = H Y by vertex, then Y^T T.
  Mat92 Ta, Tm, Tb;
  if (da >= 0) Ta.noalias() = -(H.middleCols<3>(0) * fa.J);
  if (dm >= 0) {
    Tm.noalias() = (H.middleCols<3>(0) - H.middleCols<3>(3)) * fm.J;
    Tm.noalias() += H.middleCols<3>(6) * fm.N;
  }
  if (db >= 0) Tb.noalias() = H.middleCols<3>(3) * fb.J;
  auto rowA = [&](const Mat92& T) -> Eigen::Matrix2d { return -(fa.J.transpose() * T.topRows<3>()); };
  auto rowM = [&](const Mat92& T) -> Eigen::Matrix2d {
    return fm.J.transpose() * (T.topRows<3>() - T.middleRows<3>(3)) + fm.N.transpose() * T.bottomRows<3>();
  };
  auto rowB = [&](const Mat92& T) -> Eigen::Matrix2d { return fb.J.transpose() * T.middleRows<3>(3); };
  if (da >= 0) {
    const Eigen::Vector3d gx = -ge0;
    const Eigen::Vector2d G = fa.J.transpose() * gx;
    gradient_(da) += G(0), gradient_(da + 1) += G(1);
    addBlockTo(da, da, rowA(Ta) + surfaceTerm(a, gx, fa), L);
  }
  if (dm >= 0) {
    const Eigen::Vector3d gx = ge0 - ge1;
    const Eigen::Vector2d G = fm.J.transpose() * gx + fm.N.transpose() * gn;
    gradient_(dm) += G(0), gradient_(dm + 1) += G(1);
    if (da >= 0) addPair(dm, da, rowM(Ta), L);
    addBlockTo(dm, dm, rowM(Tm) + surfaceTerm(m, gx, fm), L);
  }
  if (db >= 0) {
    const Eigen::Vector2d G = fb.J.transpose() * ge1;
    gradient_(db) += G(0), gradient_(db + 1) += G(1);
    if (da >= 0) addPair(db, da, rowB(Ta), L);
    if (dm >= 0) addPair(db, dm, rowB(Tm), L);
    addBlockTo(db, db, rowB(Tb) + surfaceTerm(b, ge1, fb), L);
  }
}

void HessianAssembler::addStretching(int a, int b, int scale, const energy::StretchingParts& d, int lane) {
  Lane& L = lanes_[lane];
  const int da = layout_->vertexDof[a], db = layout_->vertexDof[b], ds = layout_->scalarDof[scale];
  const VertexFrame &fa = (*frames_)[a], &fb = (*frames_)[b];
  // E(r, s) with r = |xb - xa|: dE/dxb = fr u = -dE/dxa, d2E/dxb2 = Hxx = (frr - fr / r) u u^T
  // + (fr / r) I, the xa-xb block -Hxx; d2E/dxb ds = frs u.
  const double k = d.frr - d.fr / d.r, c = d.fr / d.r;
  const Eigen::Vector2d ua = fa.J.transpose() * d.u, ub = fb.J.transpose() * d.u;
  const Eigen::Vector3d ga = -d.fr * d.u, gb = d.fr * d.u;
  if (da >= 0) {
    const Eigen::Vector2d G = -d.fr * ua;
    gradient_(da) += G(0), gradient_(da + 1) += G(1);
    addBlockTo(da, da, k * ua * ua.transpose() + c * fa.J.transpose() * fa.J + surfaceTerm(a, ga, fa), L);
  }
  if (db >= 0) {
    const Eigen::Vector2d G = d.fr * ub;
    gradient_(db) += G(0), gradient_(db + 1) += G(1);
    if (da >= 0) addPair(db, da, -(k * ub * ua.transpose() + c * fb.J.transpose() * fa.J), L);
    addBlockTo(db, db, k * ub * ub.transpose() + c * fb.J.transpose() * fb.J + surfaceTerm(b, gb, fb), L);
  }
  if (ds >= 0) {
    gradient_(ds) += d.fs;
    auto couple = [&](int dv, const Eigen::Vector2d& v) {  // the lower triangle: the larger DOF's row
      if (ds > dv) addTo(ds, dv, v(0), L), addTo(ds, dv + 1, v(1), L);
      else addTo(dv, ds, v(0), L), addTo(dv + 1, ds, v(1), L);
    };
    if (da >= 0) couple(da, -d.frs * ua);
    if (db >= 0) couple(db, d.frs * ub);
    addTo(ds, ds, d.fss, L);
  }
}

bool HessianAssembler::finish() {
  if (model_ == HessianModel::ProjectedSurface) addProjectedSurfaceTerms();
  const long used = std::count(touched_.begin(), touched_.end(), char(1));
  const long nnz = matrix_.nonZeros();
  // Rebuild when entries are missing, or when over half the pattern went unused (pairs that
  // separated), so factorisations do not carry dead fill.
  return merge(nnz > 1000 && used < nnz / 2);
}

bool HessianAssembler::commitPattern() { return merge(false); }

template <class Visit>
bool HessianAssembler::forEachEntry(const Slot* slotList, int slotCount, Visit&& visit) const {
  if (slotCount > kMaxReserveSlots) throw std::invalid_argument("HessianAssembler: too many slots in one term");
  struct Group {
    int dof, width;
  } grp[kMaxReserveSlots];
  int q = 0;
  for (int s = 0; s < slotCount; ++s) {
    const Slot& slot = slotList[s];
    const bool scalar = slot.kind == SlotKind::Scalar;
    const int dof = scalar ? layout_->scalarDof[slot.id] : layout_->vertexDof[slot.id];
    if (dof < 0 || std::any_of(grp, grp + q, [&](const Group& g) { return g.dof == dof; })) continue;
    grp[q++] = {dof, scalar ? 1 : 2};
  }
  for (int a = 0; a < q; ++a)
    for (int b = 0; b <= a; ++b) {
      const Group& R = grp[a].dof >= grp[b].dof ? grp[a] : grp[b];
      const Group& C = grp[a].dof >= grp[b].dof ? grp[b] : grp[a];
      for (int c = C.dof; c < C.dof + C.width; ++c)
        for (int r = std::max(R.dof, c); r < R.dof + R.width; ++r)
          if (!visit(r, c)) return false;
    }
  return true;
}

void HessianAssembler::reserve(const Slot* slotList, int slotCount) {
  // The entries a local term on these slots would add, looked up directly: through addLocal
  // with zero derivatives the chain rule ran on zeros (reserving the next pattern took 0.46
  // instead of 0.39 ms a step at 83 circles).
  Lane& lane = lanes_[0];
  forEachEntry(slotList, slotCount, [&](int r, int c) {
    if (find(r, c) < 0) lane.pending.emplace_back(r, c, 0.0);
    return true;
  });
}

bool HessianAssembler::covers(const Slot* slotList, int slotCount) const {
  return forEachEntry(slotList, slotCount, [&](int r, int c) { return find(r, c) >= 0; });
}

void HessianAssembler::addGradientOnly(const Slot* slotList, int slotCount, const double* g) {
  int offset = 0;
  for (int s = 0; s < slotCount; ++s) {
    const Slot& slot = slotList[s];
    if (slot.kind == SlotKind::Scalar) {
      if (const int dof = layout_->scalarDof[slot.id]; dof >= 0) gradient_(dof) += g[offset];
      offset += 1;
      continue;
    }
    if (const int dof = layout_->vertexDof[slot.id]; dof >= 0) {
      const VertexFrame& f = (*frames_)[slot.id];
      const Mat32& M = slot.kind == SlotKind::Position ? f.J : f.N;
      const Eigen::Vector2d G = M.transpose() * Eigen::Map<const Eigen::Vector3d>(g + offset);
      gradient_(dof) += G(0);
      gradient_(dof + 1) += G(1);
    }
    offset += 3;
  }
}

bool HessianAssembler::hasPendingEntries() const {
  return std::any_of(lanes_.begin(), lanes_.end(), [](const Lane& l) { return !l.pending.empty(); });
}

bool HessianAssembler::merge(bool shrink) {
  const int nnz = static_cast<int>(matrix_.nonZeros());
  std::vector<Eigen::Triplet<double>> extra;
  for (Lane& l : lanes_) {
    extra.insert(extra.end(), l.pending.begin(), l.pending.end());
    l.pending.clear();
  }
  if (extra.empty() && !shrink) return false;
  // The new entries sorted, duplicates summed; then merged into the columns (a column without
  // any copied whole). `moved` takes the recorded positions along.
  std::sort(extra.begin(), extra.end(), [](const auto& x, const auto& y) {
    return x.col() != y.col() ? x.col() < y.col() : x.row() < y.row();
  });
  std::size_t distinct = 0;
  for (std::size_t i = 0; i < extra.size(); ++i)
    if (distinct > 0 && extra[distinct - 1].row() == extra[i].row() && extra[distinct - 1].col() == extra[i].col())
      extra[distinct - 1] = {extra[i].row(), extra[i].col(), extra[distinct - 1].value() + extra[i].value()};
    else
      extra[distinct++] = extra[i];
  extra.resize(distinct);
  const int n = static_cast<int>(matrix_.cols());
  const int* outer = matrix_.outerIndexPtr();
  const int* inner = matrix_.innerIndexPtr();
  const double* value = matrix_.valuePtr();
  const long kept = shrink ? std::count(touched_.begin(), touched_.end(), char(1)) : nnz;
  Eigen::SparseMatrix<double> next(matrix_.rows(), n);
  next.resizeNonZeros(static_cast<Eigen::Index>(kept + extra.size()));
  int* nOuter = next.outerIndexPtr();
  int* nInner = next.innerIndexPtr();
  double* nValue = next.valuePtr();
  std::vector<char> nTouched(kept + extra.size());  // kept, so that an assembly merged halfway can still shrink
  std::vector<int> moved(nnz, -1);
  int out = 0;
  std::size_t e = 0;
  for (int c = 0; c < n; ++c) {
    nOuter[c] = out;
    int k = outer[c];
    const int end = outer[c + 1];
    if (!shrink && (e == extra.size() || extra[e].col() != c)) {
      std::copy(inner + k, inner + end, nInner + out);
      std::copy(value + k, value + end, nValue + out);
      std::copy(touched_.begin() + k, touched_.begin() + end, nTouched.begin() + out);
      std::iota(moved.begin() + k, moved.begin() + end, out);
      out += end - k;
      continue;
    }
    while (k < end || (e < extra.size() && extra[e].col() == c)) {
      const bool takeOld = k < end && (e == extra.size() || extra[e].col() != c || inner[k] <= extra[e].row());
      if (takeOld) {
        if (!shrink || touched_[k]) {
          moved[k] = out;
          nInner[out] = inner[k], nValue[out] = value[k], nTouched[out] = touched_[k];
          ++out;
        }
        ++k;
      } else if (out > nOuter[c] && nInner[out - 1] == extra[e].row()) {
        nValue[out - 1] += extra[e++].value();  // an entry that was there already
        nTouched[out - 1] = 1;
      } else {
        nInner[out] = extra[e].row(), nValue[out] = extra[e].value(), nTouched[out] = 1;
        ++out, ++e;
      }
    }
  }
  nOuter[n] = out;
  next.resizeNonZeros(out);
  nTouched.resize(out);
  for (Lane& l : lanes_) {
    if (!l.cacheValid) continue;
    for (int& k : l.cache)
      if ((k = moved[k]) < 0) l.cacheValid = false;
  }
  matrix_ = std::move(next);
  touched_ = std::move(nTouched);
  return true;
}

}  // namespace cw::core
