#include "motion/motion.h"

namespace tv {

Motion make_motion(int frames, float fps) {
    Motion m;
    m.fps = fps;
    m.joints.assign(static_cast<size_t>(frames) * kNumJoints, glm::vec3(0.0f));
    return m;
}

}  // namespace tv
