#include "core/solver/assembly.h"

#include <algorithm>

namespace cw::core {
namespace {

constexpr int kMaxLocal = 14;  // largest local energy: contact, 4 positions + 2 scalars
constexpr int kMaxReduced = 10;

}  // namespace

void HessianAssembler::begin(const DofLayout& layout, const std::vector<VertexFrame>& frames) {
  layout_ = &layout;
  frames_ = &frames;
  gradient_.setZero(layout.dofCount);
  if (matrix_.rows() != layout.dofCount) {
    matrix_.resize(layout.dofCount, layout.dofCount);
    matrix_.makeCompressed();
  }
  std::fill(matrix_.valuePtr(), matrix_.valuePtr() + matrix_.nonZeros(), 0.0);
  touched_.assign(matrix_.nonZeros(), 0);
  pending_.clear();
}

int HessianAssembler::find(int row, int col) const {
  const int* inner = matrix_.innerIndexPtr();
  const int* begin = inner + matrix_.outerIndexPtr()[col];
  const int* end = inner + matrix_.outerIndexPtr()[col + 1];
  const int* it = std::lower_bound(begin, end, row);
  return (it != end && *it == row) ? static_cast<int>(it - inner) : -1;
}

void HessianAssembler::addEntry(int row, int col, double v) {
  const int k = find(row, col);
  if (k >= 0) {
    matrix_.valuePtr()[k] += v;
    touched_[k] = 1;
  } else {
    pending_.emplace_back(row, col, v);
  }
}

void HessianAssembler::addLocal(const Slot* slots, int slotCount, const double* g, const double* H, int n) {
  // Reduced variables: the parametric DOFs the local variables depend on, and M = d(local)/d(reduced).
  Eigen::Matrix<double, kMaxLocal, kMaxReduced> M = Eigen::Matrix<double, kMaxLocal, kMaxReduced>::Zero();
  int dofs[kMaxReduced];
  int q = 0, offset = 0;
  struct Second {
    int offset, reduced;
    const VertexFrame* frame;
  } second[6];
  int secondCount = 0;
  for (int s = 0; s < slotCount; ++s) {
    const Slot& slot = slots[s];
    if (slot.kind == SlotKind::Scalar) {
      const int dof = layout_->scalarDof[slot.id];
      if (dof >= 0) {
        M(offset, q) = 1.0;
        dofs[q++] = dof;
      }
      offset += 1;
      continue;
    }
    const int dof = layout_->vertexDof[slot.id];
    if (dof >= 0) {
      const VertexFrame& f = (*frames_)[slot.id];
      M.block<3, 2>(offset, q) = slot.kind == SlotKind::Position ? f.J : f.N;
      if (slot.kind == SlotKind::Position) second[secondCount++] = {offset, q, &f};
      dofs[q++] = dof;
      dofs[q++] = dof + 1;
    }
    offset += 3;
  }
  if (q == 0) return;
  const Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxLocal, 1>> gl(g, n);
  const Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxLocal, kMaxLocal>> Hl(H, n, n);
  const auto Mq = M.topLeftCorner(n, q);
  Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxReduced, 1> G = Mq.transpose() * gl;
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxReduced, kMaxReduced> R = Mq.transpose() * Hl * Mq;
  // The surface's second derivatives: (dE/dx) . d2x/dp2 on the vertex's own 2x2 block.
  for (int k = 0; k < secondCount; ++k) {
    const Eigen::Vector3d gx = gl.segment<3>(second[k].offset);
    const int r = second[k].reduced;
    const VertexFrame& f = *second[k].frame;
    R(r, r) += gx.dot(f.xuu);
    R(r, r + 1) += gx.dot(f.xuv);
    R(r + 1, r) += gx.dot(f.xuv);
    R(r + 1, r + 1) += gx.dot(f.xvv);
  }
  for (int i = 0; i < q; ++i) {
    gradient_(dofs[i]) += G(i);
    for (int j = 0; j < q; ++j)
      if (dofs[i] >= dofs[j]) addEntry(dofs[i], dofs[j], R(i, j));
  }
}

bool HessianAssembler::finish() {
  const long used = std::count(touched_.begin(), touched_.end(), char(1));
  const long nnz = matrix_.nonZeros();
  // Rebuild when entries are missing, or when over half the pattern went unused (pairs that
  // separated), so factorisations do not carry dead fill.
  const bool shrink = nnz > 1000 && used < nnz / 2;
  if (pending_.empty() && !shrink) return false;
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
