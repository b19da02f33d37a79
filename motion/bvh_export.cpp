// bvh_export.cpp: BVH writer for solved MMM rotations (see bvh_export.h).
#include "motion/bvh_export.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>

#include "motion/display_transform.h"
#include "motion/error.h"
#include "motion/export_frame.h"
#include "motion/file_io.h"
#include "motion/output_transaction.h"

namespace tv {
namespace {

constexpr double kRadToDeg = 57.29577951308232;

// Euler angles (degrees) with R = Rz(z) * Rx(x) * Ry(y), the BVH "Zrotation Xrotation Yrotation".
// Row 2 of R is (-cos x sin y, sin x, cos x cos y), so x = atan2(R21, hypot(R20, R22)), which stays
// accurate near +-90 degrees where asin(R21) does not (a knee bent by 89.98 degrees must not come
// out as 90); at exact gimbal lock (cos x = 0) y is set to 0 and z takes the whole turn.
glm::dvec3 zxy_degrees(const glm::quat& q) {
    // In double, from the normalised quaternion: float rounding of the matrix would show as
    // ~0.1 mm errors at the hands and toes.
    const glm::dmat3 m = glm::mat3_cast(glm::normalize(glm::dquat(q.w, q.x, q.y, q.z)));
    auto at = [&](int row, int col) { return m[col][row]; };  // glm is column-major
    const double cx = std::hypot(at(2, 0), at(2, 2));
    const double x = std::atan2(at(2, 1), cx);
    double y, z;
    if (cx > 1e-12) {
        z = std::atan2(-at(0, 1), at(1, 1));
        y = std::atan2(-at(2, 0), at(2, 2));
    } else {
        y = 0.0;
        z = std::atan2(at(1, 0), at(0, 0));
    }
    return glm::dvec3(x, y, z) * kRadToDeg;
}

// The value of `angle` +- k * 360 closest to `previous`, so that curves do not jump by a turn.
double unwrap(double angle, double previous) {
    while (angle - previous > 180.0) angle -= 360.0;
    while (angle - previous < -180.0) angle += 360.0;
    return angle;
}

void append_offset(std::string& out, const std::string& indent, const glm::vec3& metres) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "%sOFFSET %.6f %.6f %.6f\n", indent.c_str(), metres.x * kBvhUnitsPerMetre,
                  metres.y * kBvhUnitsPerMetre, metres.z * kBvhUnitsPerMetre);
    out += buf;
}

void append_joint(std::string& out, const RestSkeleton& rest, int joint, int depth, bool exact) {
    const std::string indent(static_cast<size_t>(2 * depth), ' ');
    out += indent + (joint == kRoot ? "ROOT " : "JOINT ") + joint_display_name(joint) + "\n" + indent + "{\n";
    const std::string inner = indent + "  ";
    append_offset(out, inner, joint == kRoot ? glm::vec3(0.0f) : rest.offsets[joint]);
    out += inner + (joint == kRoot || exact ? "CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
                                            : "CHANNELS 3 Zrotation Xrotation Yrotation\n");
    if (joint_is_leaf(joint)) {
        // End Site half a bone further along the leaf's own bone direction; the head's at the top
        // of the head ball (display_transform.h), so that BVH tools show the body's full height.
        const glm::vec3 along = glm::normalize(rest.offsets[joint]);
        out += inner + "End Site\n" + inner + "{\n";
        append_offset(out, inner + "  ", joint == kBUN ? 2.0f * kDisplayHeadRadius * along : 0.5f * rest.offsets[joint]);
        out += inner + "}\n";
    }
    for (int c = 0; c < kNumJoints; ++c)
        if (joint_parent(c) == joint) append_joint(out, rest, c, depth + 1, exact);
    out += indent + "}\n";
}

// Joints in the depth-first order of the HIERARCHY (the order of the channels in a frame line).
void depth_first(int joint, std::vector<int>& order) {
    order.push_back(joint);
    for (int c = 0; c < kNumJoints; ++c)
        if (joint_parent(c) == joint) depth_first(c, order);
}

}  // namespace

std::string bvh_text(const RestSkeleton& rest, const SolvedMotion& solved) {
    std::string out = "HIERARCHY\n";
    append_joint(out, rest, kRoot, 0, solved.exact());
    char buf[64];
    std::snprintf(buf, sizeof buf, "MOTION\nFrames: %d\nFrame Time: %.8f\n", solved.frames, 1.0 / solved.fps);
    out += buf;
    std::vector<int> order;
    depth_first(kRoot, order);
    std::vector<glm::dvec3> previous(kNumJoints, glm::dvec3(0.0));
    std::string line;
    for (int t = 0; t < solved.frames; ++t) {
        line.clear();
        const glm::vec3 r = solved.root_translation[static_cast<size_t>(t)];
        std::snprintf(buf, sizeof buf, "%.6f %.6f %.6f", r.x * kBvhUnitsPerMetre, r.y * kBvhUnitsPerMetre, r.z * kBvhUnitsPerMetre);
        line += buf;
        for (int j : order) {
            if (solved.exact() && j != kRoot) {
                const glm::vec3 tr = solved.translations[static_cast<size_t>(t) * kNumJoints + j];
                std::snprintf(buf, sizeof buf, " %.6f %.6f %.6f", tr.x * kBvhUnitsPerMetre, tr.y * kBvhUnitsPerMetre, tr.z * kBvhUnitsPerMetre);
                line += buf;
            }
            glm::dvec3 e = joint_is_leaf(j) ? glm::dvec3(0.0) : zxy_degrees(solved.rotation(t, j));
            if (t > 0) {
                e.z = unwrap(e.z, previous[j].z);
                e.y = unwrap(e.y, previous[j].y);
                e.x = unwrap(e.x, previous[j].x);
            }
            previous[j] = e;
            std::snprintf(buf, sizeof buf, " %.6f %.6f %.6f", e.z, e.x, e.y);
            line += buf;
        }
        out += line + "\n";
    }
    return out;
}

std::vector<std::string> bvh_output_paths(const std::string& path, size_t count) {
    if (count <= 1) return {path};
    const std::filesystem::path p(path);
    std::vector<std::string> out;
    for (size_t i = 0; i < count; ++i) {
        std::filesystem::path q = p;
        q.replace_filename(p.stem().string() + "_" + std::to_string(i) + p.extension().string());
        out.push_back(q.string());
    }
    return out;
}

BvhExportReport export_bvh(const std::string& path, const std::vector<Motion>& motions, const BvhExportOptions& options) {
    if (file_extension(path) != ".bvh") throw_input_error(path, 0, "a BVH export needs the .bvh extension");
    const std::vector<std::string> paths = bvh_output_paths(path, motions.size());
    for (const std::string& p : paths) check_output_path(p);
    const std::vector<Motion> prepared = prepare_motions_for_export(motions, options.fps_out);
    // Build every file first, so that bad input anywhere writes nothing.
    BvhExportReport report;
    std::vector<std::string> texts;
    for (const Motion& m : prepared) {
        const RestSkeleton rest = build_rest_skeleton({&m});
        const SolvedMotion solved = solve_rotations(m, rest, SolveOptions{options.exact});
        texts.push_back(bvh_text(rest, solved));
        report.per_motion.push_back(compare_positions(m.joints, forward_kinematics(rest, solved)));
        report.rest.push_back(rest);
    }
    OutputTransaction all;  // name_0.bvh, name_1.bvh, ...: all of them or none
    for (size_t i = 0; i < paths.size(); ++i) write_file_atomically(paths[i], texts[i]);
    all.commit();
    report.files = paths;
    return report;
}

}  // namespace tv
