#pragma once
// Keeps a function parameter out of template argument deduction (std::type_identity_t in C++20),
// so that the optional du / dv buffers of every evaluator's evalLimitStencils accept a plain
// nullptr: the element type is deduced from the other arguments.
namespace hnuss::osd::detail {

template <class T>
struct NonDeduced {
    using type = T;
};

// T*, not deduced: an optional output pointer (nullptr skips it).
template <class T>
using OptionalOut = typename NonDeduced<T>::type*;

}  // namespace hnuss::osd::detail
