#pragma once
// The bodies of the libFuzzer targets (fuzz_obj_reader.cpp, fuzz_pipeline.cpp), shared with
// tests/test_fuzz_regressions.cpp, which runs every input kept in tests/fuzz_regressions/
// through them in the normal and the sanitizer builds.
//
// An input hnuss refuses (far::Error, the one-line message a user sees) is an expected outcome.
// Anything else is a finding: a crash or sanitizer report, another exception type, or an
// OracleFailure thrown by the checks below on an input hnuss accepted (a round trip through
// writeObj that changes the mesh, a non-finite or non-affine stencil, an evaluator that disagrees
// with the reference). Under libFuzzer an escaping exception aborts the run with its message.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace hnuss::fuzz {

class OracleFailure : public std::logic_error {
public:
    explicit OracleFailure(const std::string& what) : std::logic_error("oracle: " + what) {}
};

// Inputs larger than this are skipped (return false): the fuzzer should explore structure, not
// size (the reader's own size limits are tested by tests/test_obj_io.cpp).
constexpr size_t kMaxReaderInputBytes = 64 * 1024;
constexpr size_t kMaxPipelineInputBytes = 8 * 1024;

// far::parseObj on the bytes; when the text is accepted and validates as a Mesh, writeObj and
// parse again: the reloaded mesh must have the same faces, positions, weights and intervals.
// Returns false if the input was skipped or refused.
bool runObjReader(const uint8_t* data, size_t size);

// Read, validate, refine to level 2, factorize, evaluate with CpuEvaluator (compared with
// far::applyTable level by level) and build limit stencils at a few locations per face
// (evaluated too). Small caps on vertices, faces and valence keep one input in milliseconds.
bool runPipeline(const uint8_t* data, size_t size);

}  // namespace hnuss::fuzz
