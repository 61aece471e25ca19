// Following a location (face, u, v) down the refinement levels: which child holds it, its
// parameter there, and the frame that takes derivatives in the child back to the control face.
// Internal to far (the limit factory).
#pragma once

#include <Eigen/Dense>
#include <array>

#include "limit_rows.h"

namespace hnuss::far::limit {

// 2x2 matrix T with gradient_control = T * gradient_leaf (row-major).
struct Frame {
    double t[4] = {1, 0, 0, 1};
    // Descending into a child with (u', v') = J (u, v) + c: g_parent = J^T g_child, T <- T J^T.
    void descend(double j00, double j01, double j10, double j11) {
        const double a = t[0] * j00 + t[1] * j01, b = t[0] * j10 + t[1] * j11;
        const double c = t[2] * j00 + t[3] * j01, d = t[2] * j10 + t[3] * j11;
        t[0] = a, t[1] = b, t[2] = c, t[3] = d;
    }
};

// Moves (u, v) of a face into its child `k` of `count` (split_step.h / nurss_step.h order) and
// updates the frame. splitKind: for two children, 0 if the face's edge 0 is nonzero, else 1.
void intoChild(int count, int splitKind, int k, double& u, double& v, Frame& fr);

// The child of `count` (as in intoChild) that holds (u, v).
int childContaining(int count, int splitKind, double u, double v);

// Inverse of intoChild for the parameter only.
void outOfChild(int count, int splitKind, int k, double& u, double& v);

// Rows over G in the leaf frame -> the control frame (g = T g, H = T H T^T); first derivatives
// with frame f1, second with f2.
void rowsToControlFrame(const Frame& f1, const Frame& f2, std::array<Eigen::RowVectorXd, kQuantities>& r);

}  // namespace hnuss::far::limit
