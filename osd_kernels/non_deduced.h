#pragma once
// Keeps a function parameter out of template argument deduction (std::type_identity_t in C++20),
// so that the optional du / dv buffers of the GPU evaluators' evalLimitStencils accept a plain
// nullptr: the element type is deduced from the other arguments.
namespace hnuss::osd::detail {

template <class T>
struct NonDeduced {
    using type = T;
};

}  // namespace hnuss::osd::detail
