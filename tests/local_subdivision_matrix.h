#pragma once
// The local 4n x 4n matrix S_n around an extraordinary n-gon, read out of the refinement tables
// (the Appendix's matrix, assembled from what the rules produced, not from the rule code).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <set>
#include <vector>

#include "far/mesh.h"
#include "far/refiner.h"
#include "far/stencil_table.h"

namespace hnuss::test {

inline double weightAt(const far::StencilTable<double>& t, int row, int source) {
    for (int k = 0; k < t.sizes[row]; ++k)
        if (t.indices[t.offsets[row] + k] == source) return t.weights[t.offsets[row] + k];
    return 0.0;
}

// Local 4n x 4n matrix S_n around the (unique) extraordinary n-gon of `level`, read from the
// table of level+1: rows/columns P^{0,0}_j, P^{1,0}_j, P^{0,1}_j, P^{1,1}_j. Fails the test if a
// row uses a vertex outside the set (the local scheme must be closed).
inline Eigen::MatrixXd localSubdivisionMatrix(const far::Refiner& r, int level, int n) {
    const far::Mesh& m = r.mesh(level);
    int ngon = -1;
    for (int f = 0; f < m.numFaces(); ++f)
        if (m.faceSize(f) == n) {
            EXPECT_EQ(ngon, -1) << "more than one " << n << "-gon";
            ngon = f;
        }
    EXPECT_GE(ngon, 0);
    std::vector<int> oldIds;             // 4n vertices of `level`
    std::vector<far::ChildOrigin> kids;  // their counterparts one level down
    for (int j = 0; j < n; ++j) {
        const int c = m.faceVertex(ngon, j);
        EXPECT_EQ(m.valence(c), 4);
        // The quad at c that does not touch the n-gon: (c, X, Z, Y).
        int quadCorner = -1;
        for (int s = 0; s < 4; ++s) {
            const int f = m.vertexFace(c, s);
            bool touches = false;
            for (int k = 0; k < m.faceSize(f); ++k) {
                const int w = m.faceVertex(f, k);
                for (int q = 0; q < n; ++q)
                    if (w != c && m.faceVertex(ngon, q) == w) touches = true;
            }
            if (f != ngon && !touches) quadCorner = m.vertexCorner(c, s);
        }
        EXPECT_GE(quadCorner, 0);
        const int hX = quadCorner, hZ = m.heNext(hX), hY = m.heNext(hZ);
        const int X = m.heTip(hX), Z = m.heTip(hZ), Y = m.heTip(hY);
        oldIds.insert(oldIds.end(), {c, X, Y, Z});
        kids.push_back({far::ChildKind::Vertex, c});
        kids.push_back({far::ChildKind::Edge, m.heEdge(hX)});
        kids.push_back({far::ChildKind::Edge, m.heEdge(m.heNext(hY))});
        kids.push_back({far::ChildKind::Face, m.heFace(hX)});
    }
    const auto& origins = r.origins(level + 1);
    std::vector<int> newIds;
    for (const far::ChildOrigin& k : kids) {
        int found = -1;
        for (int i = 0; i < static_cast<int>(origins.size()); ++i)
            if (origins[i].kind == k.kind && origins[i].index == k.index) found = i;
        EXPECT_GE(found, 0);
        newIds.push_back(found);
    }
    const auto& table = r.levelTable(level + 1);
    std::set<int> inSet(oldIds.begin(), oldIds.end());
    EXPECT_EQ(static_cast<int>(inSet.size()), 4 * n);
    Eigen::MatrixXd S(4 * n, 4 * n);
    for (int a = 0; a < 4 * n; ++a) {
        const int row = newIds[a];
        for (int k = 0; k < table.sizes[row]; ++k)
            EXPECT_TRUE(inSet.count(table.indices[table.offsets[row] + k]))
                << "row of new vertex " << row << " reaches outside the 2-ring";
        for (int b = 0; b < 4 * n; ++b) S(a, b) = weightAt(table, row, oldIds[b]);
    }
    return S;
}

}  // namespace hnuss::test
