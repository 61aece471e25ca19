#include "face_descent.h"

#include <algorithm>

namespace hnuss::far::limit {

// Moves (u, v) of a face into its child `k` of `count` (split_step.h / nurss_step.h order) and
// updates the frame. splitKind: for two children, 0 if the face's edge 0 is nonzero, else 1.
void intoChild(int count, int splitKind, int k, double& u, double& v, Frame& fr) {
    const double u0 = u, v0 = v;
    if (count == 4) {
        switch (k) {
            case 0: u = 2 * u0, v = 2 * v0, fr.descend(2, 0, 0, 2); break;
            case 1: u = 2 * v0, v = 2 * (1 - u0), fr.descend(0, 2, -2, 0); break;
            case 2: u = 2 * (1 - u0), v = 2 * (1 - v0), fr.descend(-2, 0, 0, -2); break;
            default: u = 2 * (1 - v0), v = 2 * u0, fr.descend(0, -2, 2, 0); break;
        }
    } else if (count == 2) {
        if (splitKind == 0) {
            u = k == 0 ? 2 * u0 : 2 * u0 - 1, v = v0, fr.descend(2, 0, 0, 1);
        } else {
            u = k == 0 ? 2 * v0 : 2 * v0 - 1, v = 1 - u0, fr.descend(0, 2, -1, 0);
        }
    }
    u = std::clamp(u, 0.0, 1.0);
    v = std::clamp(v, 0.0, 1.0);
}

int childContaining(int count, int splitKind, double u, double v) {
    if (count == 4) {
        const bool hu = u >= 0.5, hv = v >= 0.5;
        return hu ? (hv ? 2 : 1) : (hv ? 3 : 0);
    }
    if (count == 2) return (splitKind == 0 ? u : v) >= 0.5 ? 1 : 0;
    return 0;
}

// Inverse of intoChild for the parameter only.
void outOfChild(int count, int splitKind, int k, double& u, double& v) {
    const double a = u, b = v;
    if (count == 4) {
        switch (k) {
            case 0: u = a / 2, v = b / 2; break;
            case 1: v = a / 2, u = 1 - b / 2; break;
            case 2: u = 1 - a / 2, v = 1 - b / 2; break;
            default: u = b / 2, v = 1 - a / 2; break;
        }
    } else if (count == 2) {
        if (splitKind == 0) u = (k == 0 ? a : a + 1) / 2, v = b;
        else v = (k == 0 ? a : a + 1) / 2, u = 1 - b;
    }
}

// Rows over G in the leaf frame -> the control frame (g = T g, H = T H T^T); first derivatives
// with frame f1, second with f2.
void rowsToControlFrame(const Frame& f1, const Frame& f2, std::array<Eigen::RowVectorXd, kQuantities>& r) {
    const Eigen::RowVectorXd du = r[kDu], dv = r[kDv];
    r[kDu] = f1.t[0] * du + f1.t[1] * dv;
    r[kDv] = f1.t[2] * du + f1.t[3] * dv;
    const double* t = f2.t;
    const Eigen::RowVectorXd duu = r[kDuu], duv = r[kDuv], dvv = r[kDvv];
    r[kDuu] = t[0] * t[0] * duu + 2 * t[0] * t[1] * duv + t[1] * t[1] * dvv;
    r[kDuv] = t[0] * t[2] * duu + (t[0] * t[3] + t[1] * t[2]) * duv + t[1] * t[3] * dvv;
    r[kDvv] = t[2] * t[2] * duu + 2 * t[2] * t[3] * duv + t[3] * t[3] * dvv;
}

}  // namespace hnuss::far::limit
