#pragma once
// One place that decides how GL is reached: libepoxy resolves every GL entry point of the current
// context (core profile, any 4.x), and GLFW must then not include a GL header of its own.
#include <epoxy/gl.h>
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
