#include "limit_eval.h"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <system_error>

#include "far/error.h"
#include "examples/common/json.h"

namespace hnuss::cli {

ControlPoints controlPoints(const far::ObjData& obj) {
    ControlPoints p;
    if (obj.weights.empty()) {
        p.data = obj.positions;
        p.stride = 3;
        return p;
    }
    const size_t n = obj.weights.size();
    p.stride = 4;
    p.data.resize(4 * n);
    for (size_t v = 0; v < n; ++v) {
        const double w = obj.weights[v];
        for (int c = 0; c < 3; ++c) p.data[4 * v + c] = w * obj.positions[3 * v + c];
        p.data[4 * v + 3] = w;
    }
    return p;
}

LimitSamples evaluateLimit(far::LimitStencilFactory& factory, const ControlPoints& points,
                           const std::vector<far::LimitLocation>& locations,
                           const std::string& meshPath,
                           const std::function<std::string(size_t)>& where) {
    const size_t n = locations.size();
    LimitSamples out;
    out.position.resize(3 * n);
    out.du.resize(3 * n);
    out.dv.resize(3 * n);
    if (n == 0) return out;

    far::LimitPoints lp;
    try {
        const far::LimitStencilTable<double> table = factory.create(locations);
        lp = far::applyLimitTable(table, points.data, points.stride);
    } catch (const far::Error& e) {
        rethrowWithMesh(meshPath, e);
    }
    const size_t s = static_cast<size_t>(points.stride);
    if (lp.position.size() != s * n || lp.du.size() != s * n || lp.dv.size() != s * n)
        throw far::Error("internal error: the limit table gave " +
                         std::to_string(lp.position.size() / s) + " points for " +
                         std::to_string(n) + " locations");

    for (size_t i = 0; i < n; ++i) {
        const double* P = &lp.position[s * i];
        const double* U = &lp.du[s * i];
        const double* V = &lp.dv[s * i];
        if (s == 3) {
            for (int c = 0; c < 3; ++c) {
                out.position[3 * i + c] = P[c];
                out.du[3 * i + c] = U[c];
                out.dv[3 * i + c] = V[c];
            }
            continue;
        }
        // Rational: p = P / w; dp = (dP - p dw) / w (quotient rule).
        const double w = P[3];
        if (!(w > 0.0) || !std::isfinite(w))
            throw far::Error(where(i) + ": the limit weight is " + shortNumber(w) +
                             " (not > 0): cannot project the rational point");
        for (int c = 0; c < 3; ++c) {
            const double p = P[c] / w;
            out.position[3 * i + c] = p;
            out.du[3 * i + c] = (U[c] - p * U[3]) / w;
            out.dv[3 * i + c] = (V[c] - p * V[3]) / w;
        }
    }
    // Not-a-number or infinite output is never written: it is a failure of the evaluation.
    for (size_t i = 0; i < n; ++i)
        for (int c = 0; c < 3; ++c)
            if (!std::isfinite(out.position[3 * i + c]) || !std::isfinite(out.du[3 * i + c]) ||
                !std::isfinite(out.dv[3 * i + c]))
                throw far::Error(where(i) + ": the limit position or a derivative is not finite");
    return out;
}

void appendNumber(std::string& out, double x) {
    if (x == 0.0) x = 0.0;  // "-0" only confuses readers
    // std::to_chars with a precision is specified as printf's %.17g, and is several times faster
    // (formatting is a good part of `limit`'s time).
    char buf[40];
    const auto r = std::to_chars(buf, buf + sizeof buf, x, std::chars_format::general, 17);
    out.append(buf, r.ec == std::errc() ? static_cast<size_t>(r.ptr - buf) : 0);
}

}  // namespace hnuss::cli
