#pragma once
// Small helpers of the far tests: an OBJ text parsed as the file "test.obj", and the message of
// the far::Error a call throws ("<no error>" if it throws none).
#include <sstream>
#include <string>
#include <utility>

#include "far/error.h"
#include "far/obj_io.h"

namespace hnuss::test {

inline far::ObjData parseObjText(const std::string& text) {
    std::istringstream in(text);
    return far::parseObj(in, "test.obj");
}

template <class F>
std::string errorOf(F&& f) {
    try {
        std::forward<F>(f)();
    } catch (const far::Error& e) {
        return e.what();
    }
    return "<no error>";
}

}  // namespace hnuss::test
