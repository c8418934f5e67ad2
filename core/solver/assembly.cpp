#include "core/solver/assembly.h"

#include <algorithm>

namespace cw::core {
void HessianAssembler::begin(const DofLayout& layout, const std::vector<VertexFrame>& frames, HessianModel model) {
  layout_ = &layout;
  frames_ = &frames;
  model_ = model;
  gradient_.setZero(layout.dofCount);
  if (matrix_.rows() != layout.dofCount) {
    matrix_.resize(layout.dofCount, layout.dofCount);
    matrix_.makeCompressed();
  }
  std::fill(matrix_.valuePtr(), matrix_.valuePtr() + matrix_.nonZeros(), 0.0);
  touched_.assign(matrix_.nonZeros(), 0);
  pending_.clear();
  if (mode_ == Mode::Record) cacheValid_ = false;  // an assembly abandoned halfway
  mode_ = Mode::Search;
}

void HessianAssembler::beginFixedBlock() {
  cursor_ = 0;
  if (cacheValid_) {
    mode_ = Mode::Replay;
  } else {
    mode_ = Mode::Record;
    cache_.clear();
    recordFailed_ = false;
  }
}

void HessianAssembler::endFixedBlock() {
  if (mode_ == Mode::Record) cacheValid_ = !recordFailed_;
  if (mode_ == Mode::Replay && cursor_ != cache_.size()) cacheValid_ = false;
  mode_ = Mode::Search;
}

int HessianAssembler::find(int row, int col) const {
  const int* inner = matrix_.innerIndexPtr();
  const int* begin = inner + matrix_.outerIndexPtr()[col];
  const int* end = inner + matrix_.outerIndexPtr()[col + 1];
  const int* it = std::lower_bound(begin, end, row);
  return (it != end && *it == row) ? static_cast<int>(it - inner) : -1;
}

int HessianAssembler::position(int row, int col) {
  if (mode_ == Mode::Replay) {
    if (cursor_ < cache_.size()) return cache_[cursor_++];
    cacheValid_ = false;  // the sequence changed: search from here on
    mode_ = Mode::Search;
  }
  const int k = find(row, col);
  if (mode_ == Mode::Record) {
    cache_.push_back(k);
    recordFailed_ = recordFailed_ || k < 0;
  }
  return k;
}

void HessianAssembler::addEntry(int row, int col, double v) {
  const int k = position(row, col);
  if (k >= 0) {
    matrix_.valuePtr()[k] += v;
    touched_[k] = 1;
  } else {
    pending_.emplace_back(row, col, v);
  }
}

void HessianAssembler::addBlock(int r, int c, const Eigen::Matrix2d& R) {
  double* val = matrix_.valuePtr();
  const int* inner = matrix_.innerIndexPtr();
  // Column c holds rows r and r + 1 next to each other, and so does column c + 1 (or just row
  // r + 1 of a diagonal block).
  const int k0 = position(r, c);
  if (k0 >= 0 && k0 + 1 < matrix_.outerIndexPtr()[c + 1] && inner[k0 + 1] == r + 1) {
    val[k0] += R(0, 0), val[k0 + 1] += R(1, 0);
    touched_[k0] = touched_[k0 + 1] = 1;
  } else {
    if (k0 >= 0) val[k0] += R(0, 0), touched_[k0] = 1;
    else pending_.emplace_back(r, c, R(0, 0));
    addEntry(r + 1, c, R(1, 0));
  }
  if (r == c) {
    addEntry(r + 1, c + 1, R(1, 1));
    return;
  }
  const int k1 = position(r, c + 1);
  if (k1 >= 0 && k1 + 1 < matrix_.outerIndexPtr()[c + 2] && inner[k1 + 1] == r + 1) {
    val[k1] += R(0, 1), val[k1 + 1] += R(1, 1);
    touched_[k1] = touched_[k1 + 1] = 1;
  } else {
    if (k1 >= 0) val[k1] += R(0, 1), touched_[k1] = 1;
    else pending_.emplace_back(r, c + 1, R(0, 1));
    addEntry(r + 1, c + 1, R(1, 1));
  }
}

void HessianAssembler::addLocal(const Slot* slots, int slotCount, const double* g, const double* H, int n, bool spring) {
  // DOF groups: a free vertex (two DOFs, reached through its position slot via J and through its
  // normal slot via N) or a free scalar. Slots of one vertex are merged before scattering.
  struct Part {
    int offset;
    const Eigen::Matrix<double, 3, 2>* M;
  };
  struct Group {
    int dof;
    bool vertex;
    int parts;
    Part part[2];
    int scalarOffset;
  } grp[6];
  int q = 0, offset = 0;
  for (int s = 0; s < slotCount; ++s) {
    const Slot& slot = slots[s];
    if (slot.kind == SlotKind::Scalar) {
      const int dof = layout_->scalarDof[slot.id];
      if (dof >= 0) grp[q++] = {dof, false, 0, {}, offset};
      offset += 1;
      continue;
    }
    const int dof = layout_->vertexDof[slot.id];
    if (dof >= 0) {
      const VertexFrame& f = (*frames_)[slot.id];
      const Part part{offset, slot.kind == SlotKind::Position ? &f.J : &f.N};
      int k = 0;
      while (k < q && !(grp[k].vertex && grp[k].dof == dof)) ++k;
      if (k == q) grp[q++] = {dof, true, 0, {}, 0};
      grp[k].part[grp[k].parts++] = part;
    }
    offset += 3;
  }
  if (q == 0) return;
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
        addBlock(R.dof, C.dof, block);
      } else if (R.vertex) {
        Eigen::Vector2d v = Eigen::Vector2d::Zero();
        for (int i = 0; i < R.parts; ++i) v += R.part[i].M->transpose() * Hl.block<3, 1>(R.part[i].offset, C.scalarOffset);
        addEntry(R.dof, C.dof, v(0));
        addEntry(R.dof + 1, C.dof, v(1));
      } else if (C.vertex) {
        Eigen::RowVector2d v = Eigen::RowVector2d::Zero();
        for (int j = 0; j < C.parts; ++j) v += Hl.block<1, 3>(R.scalarOffset, C.part[j].offset) * *C.part[j].M;
        addEntry(R.dof, C.dof, v(0));
        addEntry(R.dof, C.dof + 1, v(1));
      } else {
        addEntry(R.dof, C.dof, Hl(R.scalarOffset, C.scalarOffset));
      }
    }
  }
  // The surface's second derivatives: (dE/dx) . d2x/dp2 on the vertex's own 2x2 block.
  if (spring && model_ == HessianModel::SpringsGaussNewton) return;
  for (int s = 0, off = 0; s < slotCount; ++s) {
    const Slot& slot = slots[s];
    if (slot.kind != SlotKind::Position) {
      off += slot.kind == SlotKind::Scalar ? 1 : 3;
      continue;
    }
    const int dof = layout_->vertexDof[slot.id];
    if (dof >= 0) {
      const VertexFrame& f = (*frames_)[slot.id];
      const Eigen::Vector3d gx = Eigen::Map<const Eigen::Vector3d>(g + off);
      Eigen::Matrix2d S;
      S << gx.dot(f.xuu), gx.dot(f.xuv), gx.dot(f.xuv), gx.dot(f.xvv);
      addBlock(dof, dof, S);
    }
    off += 3;
  }
}

bool HessianAssembler::finish() {
  const long used = std::count(touched_.begin(), touched_.end(), char(1));
  const long nnz = matrix_.nonZeros();
  // Rebuild when entries are missing, or when over half the pattern went unused (pairs that
  // separated), so factorisations do not carry dead fill.
  const bool shrink = nnz > 1000 && used < nnz / 2;
  if (pending_.empty() && !shrink) return false;
  cacheValid_ = false;
  std::vector<Eigen::Triplet<double>> all;
  all.reserve(used + pending_.size());
  for (int c = 0; c < matrix_.outerSize(); ++c)
    for (int k = matrix_.outerIndexPtr()[c]; k < matrix_.outerIndexPtr()[c + 1]; ++k)
      if (touched_[k] || !shrink) all.emplace_back(matrix_.innerIndexPtr()[k], c, matrix_.valuePtr()[k]);
  all.insert(all.end(), pending_.begin(), pending_.end());
  matrix_.setFromTriplets(all.begin(), all.end());
  matrix_.makeCompressed();
  touched_.assign(matrix_.nonZeros(), 1);
  pending_.clear();
  return true;
}

}  // namespace cw::core
