// The VertexSpan forms of the CPU evaluators' calls (osd_kernels/vertex_span.h) are the pointer
// forms in fewer arguments: the same results bit for bit, the same optional outputs, the same
// checks. The pointer forms are checked against independent sums in test_cpu_evaluator and
// test_limit; this pins the forwarding (which output goes where, which count with which buffer).
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "far/error.h"
#include "far/limit_stencil_factory.h"
#include "far/obj_io.h"
#include "far/refiner.h"
#include "osd_kernels/cpu_evaluator.h"
#include "osd_kernels/omp_evaluator.h"

using namespace hnuss;
using osd::BufferDescriptor;

namespace {

const std::string kCube = std::string(HNUSS_SOURCE_DIR) + "/examples/data/cube_nonuniform.obj";

template <class F>
std::string errorOf(F&& f) {
    try {
        f();
    } catch (const far::Error& e) {
        return e.what();
    }
    return "<no error>";
}

template <class Evaluator>
class VertexSpanForms : public ::testing::Test {};
using Evaluators = ::testing::Types<osd::CpuEvaluator, osd::OmpEvaluator>;
TYPED_TEST_SUITE(VertexSpanForms, Evaluators);

TYPED_TEST(VertexSpanForms, StencilsMatchThePointerForm) {
    using E = TypeParam;
    const far::ObjData obj = far::readObj(kCube);
    far::Refiner refiner(far::Mesh::fromDescriptor(obj.topology));
    refiner.refineTo(2);
    const far::StencilTable<double> table = refiner.factorizedTable(2);
    // Sources at offset 1 with stride 4; destination at offset 2 with stride 5.
    std::vector<double> src(1 + 4 * obj.positions.size() / 3);
    for (size_t v = 0; v < obj.positions.size() / 3; ++v)
        for (int c = 0; c < 3; ++c) src[1 + 4 * v + c] = obj.positions[3 * v + c];
    const BufferDescriptor srcDesc(1, 3, 4), dstDesc(2, 3, 5);
    const int64_t dstCount = 2 + 5 * int64_t(table.numStencils());
    std::vector<double> byPointers(dstCount, -7.0), bySpans(dstCount, -7.0);
    E::evalStencils(src.data(), int64_t(src.size()), srcDesc, byPointers.data(), dstCount, dstDesc, table, 3, 40);
    E::evalStencils({src.data(), int64_t(src.size()), srcDesc}, {bySpans.data(), dstCount, dstDesc}, table, 3, 40);
    EXPECT_EQ(byPointers, bySpans);
    EXPECT_NE(byPointers[2 + 5 * 3], -7.0) << "stencil 3 was not written";
    EXPECT_EQ(byPointers[2 + 5 * 40], -7.0) << "stencil 40 is past the range";
}

TYPED_TEST(VertexSpanForms, LimitOutputsGoWhereTheyAreNamed) {
    using E = TypeParam;
    const far::ObjData obj = far::readObj(kCube);
    far::LimitStencilFactory factory(far::Mesh::fromDescriptor(obj.topology));
    std::vector<far::LimitLocation> at;
    for (int f = 0; f < factory.numFaces(); ++f) at.push_back({f, 0.25, 0.6});
    far::LimitOptions options;
    options.secondDerivatives = true;
    const far::LimitStencilTable<double> table = factory.create(at, options);
    const int64_t n = int64_t(at.size());
    const BufferDescriptor xyz(0, 3, 3);
    const int64_t srcCount = int64_t(obj.positions.size());

    std::vector<double> p(3 * n), du(3 * n), dv(3 * n);
    E::evalLimitStencils(obj.positions.data(), srcCount, xyz, p.data(), 3 * n, xyz, du.data(), 3 * n, xyz, dv.data(),
                         3 * n, xyz, table);
    std::vector<double> sp(3 * n), sdu(3 * n), sdv(3 * n);
    E::evalLimitStencils({obj.positions.data(), srcCount, xyz},
                         {{sp.data(), 3 * n, xyz}, {sdu.data(), 3 * n, xyz}, {sdv.data(), 3 * n, xyz}}, table);
    EXPECT_EQ(p, sp);
    EXPECT_EQ(du, sdu);
    EXPECT_EQ(dv, sdv);
    EXPECT_NE(du, dv);

    // Positions alone: du and dv left out are not computed.
    std::vector<double> only(3 * n);
    E::evalLimitStencils({obj.positions.data(), srcCount, xyz}, {{only.data(), 3 * n, xyz}}, table);
    EXPECT_EQ(only, p);

    // Second derivatives; duv left null is skipped.
    std::vector<double> uu(3 * n), uv(3 * n), vv(3 * n);
    E::evalLimitSecondDerivatives(obj.positions.data(), srcCount, xyz, uu.data(), 3 * n, xyz, uv.data(), 3 * n, xyz,
                                  vv.data(), 3 * n, xyz, table);
    std::vector<double> suu(3 * n), svv(3 * n);
    E::evalLimitSecondDerivatives({obj.positions.data(), srcCount, xyz},
                                  {{suu.data(), 3 * n, xyz}, {nullptr, 0, xyz}, {svv.data(), 3 * n, xyz}}, table);
    EXPECT_EQ(uu, suu);
    EXPECT_EQ(vv, svv);
}

TYPED_TEST(VertexSpanForms, CountsAreCheckedAgainstTheirOwnBuffer) {
    using E = TypeParam;
    const far::ObjData obj = far::readObj(kCube);
    far::LimitStencilFactory factory(far::Mesh::fromDescriptor(obj.topology));
    const far::LimitStencilTable<double> table = factory.create({{0, 0.5, 0.5}, {1, 0.5, 0.5}});
    const BufferDescriptor xyz(0, 3, 3);
    const int64_t srcCount = int64_t(obj.positions.size());
    std::vector<double> p(6), du(6);
    // du one element short: the error names du, as the pointer form's does.
    const std::string spans = errorOf([&] {
        E::evalLimitStencils({obj.positions.data(), srcCount, xyz}, {{p.data(), 6, xyz}, {du.data(), 5, xyz}}, table);
    });
    const std::string pointers = errorOf([&] {
        E::evalLimitStencils(obj.positions.data(), srcCount, xyz, p.data(), 6, xyz, du.data(), 5, xyz, nullptr, 0, xyz,
                             table);
    });
    EXPECT_EQ(spans, pointers);
    EXPECT_NE(spans.find("du"), std::string::npos) << spans;
    // The source one vertex short.
    EXPECT_NE(errorOf([&] { E::evalLimitStencils({obj.positions.data(), srcCount - 3, xyz}, {{p.data(), 6, xyz}}, table); }),
              "<no error>");
}

}  // namespace
