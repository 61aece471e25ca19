#pragma once
// The viewer's command line:
//   hnuss_viewer [MESH.obj] [--backend B] [--tess K] [--first-level section42|section3]
//                [--animation twist|wave|none] [--strip S --scale X] [--size WxH]
//                [--frames N] [--screenshot OUT.png] [--panel] [--no-cage] [--checker]
// --frames or --screenshot selects the headless mode. Bad usage throws UsageError.
#include <stdexcept>
#include <string>

#include "animation.h"
#include "far/refine_options.h"

namespace hnuss::viewer {

class UsageError : public std::runtime_error {
public:
    explicit UsageError(const std::string& message) : std::runtime_error(message) {}
};

struct ViewerOptions {
    std::string meshPath;  // default: the bundled closed_ep56.obj
    std::string backend = "serial";
    int tess = 16;
    far::FirstLevelRule firstLevelRule = far::FirstLevelRule::Section42;
    bool foldGuard = true;  // far/fold_guard.h on the rest pose, for section42
    AnimationSettings animation;
    int strip = -1;          // with scale: that strip's interval times scale
    double stripScale = 1.0;
    int width = 0, height = 0;  // 0: 800x600 headless, 1280x800 interactive
    bool headless = false;
    int frames = 1;
    std::string screenshotPath;  // headless: empty = no PNG
    bool panel = false;          // headless: draw the panel into the screenshot too
    bool cage = true;
    bool checker = false;  // a checker through the mesh's texture coordinates (vt)
    bool help = false;
};

ViewerOptions parseViewerOptions(int argc, char** argv);
std::string viewerUsage();

// The bundled meshes (examples/data) and the default one.
std::string bundledMeshDirectory();
std::string defaultMeshPath();

}  // namespace hnuss::viewer
