// retarget.cpp: joint mappings (presets, detection, JSON) and BVH -> MMM retargeting.
// The conventions (axes, scale, the MMM Mrot placement) are documented in retarget.h.
#include "motion/retarget.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include <glm/geometric.hpp>
#include <nlohmann/json.hpp>

#include "motion/error.h"
#include "motion/file_io.h"
#include "motion/resample.h"

namespace tv {
namespace {

MmmSource joint(const char* name) { return {MmmSource::Kind::kJoint, name, "", 0.0}; }
MmmSource lerp(const char* a, const char* b, double t) { return {MmmSource::Kind::kLerp, a, b, t}; }
MmmSource mrot(const char* ankle, const char* toe) { return {MmmSource::Kind::kMrot, ankle, toe, 0.0}; }

// Bandai Namco: joint_Root is a fixed origin; Hips carries the motion. Shoulder_* are the clavicle
// bases, UpperArm_* the shoulder joints. Chest sits ~50 MMM units below the MMM thorax (BT), and the
// Bandai Neck at the MMM lower neck, so BT is taken halfway between Chest and Neck (which lands
// within a few units of the MMM reference height). Toes_* are the balls of the feet (the End Sites
// have zero offsets), which is what MMM LF/RF are.
JointMapping make_bandai() {
    JointMapping m;
    m.name = "bandai-namco";
    m.sources = {
        joint("Hips"), joint("Spine"), lerp("Chest", "Neck", 0.5), joint("Neck"), joint("Head"),
        joint("UpperArm_L"), joint("LowerArm_L"), joint("Hand_L"),
        joint("UpperArm_R"), joint("LowerArm_R"), joint("Hand_R"),
        joint("UpperLeg_L"), joint("LowerLeg_L"), joint("Foot_L"), mrot("Foot_L", "Toes_L"), joint("Toes_L"),
        joint("UpperLeg_R"), joint("LowerLeg_R"), joint("Foot_R"), mrot("Foot_R", "Toes_R"), joint("Toes_R"),
    };
    return m;
}

// CMU (cgspeed conversion, 31 joints): LHipJoint/lowerback/lowerneck/*Collar are zero-length
// helper joints. Chest (~2 units above Hips) is the lumbar spine (MMM BP), Chest2 (~4) the lower
// thorax, Neck the base of the neck (MMM BLN, at shoulder height) and Head the top of the neck
// (MMM BUN). The MMM thorax BT, just below the shoulders, is halfway between Chest2 and Neck.
// The CMU Hips joint sits ~1.6 units (~57 MMM units) above the hip joints, whereas the MMM root is
// level with them (LHsegment is a pure sideways offset), so the root is the midpoint of the hips.
JointMapping make_cmu() {
    JointMapping m;
    m.name = "cmu";
    m.sources = {
        lerp("LeftHip", "RightHip", 0.5), joint("Chest"), lerp("Chest2", "Neck", 0.5), joint("Neck"), joint("Head"),
        joint("LeftShoulder"), joint("LeftElbow"), joint("LeftWrist"),
        joint("RightShoulder"), joint("RightElbow"), joint("RightWrist"),
        joint("LeftHip"), joint("LeftKnee"), joint("LeftAnkle"), mrot("LeftAnkle", "LeftToe"), joint("LeftToe"),
        joint("RightHip"), joint("RightKnee"), joint("RightAnkle"), mrot("RightAnkle", "RightToe"), joint("RightToe"),
    };
    return m;
}

std::vector<std::string> source_names(const MmmSource& s) {
    if (s.kind == MmmSource::Kind::kJoint) return {s.a};
    return {s.a, s.b};
}

std::vector<std::string> missing_joints(const BvhMotion& bvh, const JointMapping& mapping) {
    std::vector<std::string> missing;
    for (const MmmSource& s : mapping.sources)
        for (const std::string& n : source_names(s))
            if (bvh.find_joint(n) < 0 && std::find(missing.begin(), missing.end(), n) == missing.end())
                missing.push_back(n);
    return missing;
}

std::string join(const std::vector<std::string>& items, size_t limit = 8) {
    std::string out;
    for (size_t i = 0; i < items.size() && i < limit; ++i) out += (i ? ", " : "") + items[i];
    if (items.size() > limit) out += ", ... (" + std::to_string(items.size()) + " in all)";
    return out;
}

// Unit vector perpendicular to u in the vertical plane through u, pointing down; for a vertical
// u (foot pointing straight down/up) falls back to any horizontal direction (degenerate foot).
glm::dvec3 down_in_plane(const glm::dvec3& u) {
    const glm::dvec3 down(0.0, -1.0, 0.0);
    glm::dvec3 n = down - glm::dot(down, u) * u;
    const double len = glm::length(n);
    if (len < 1e-9) return glm::dvec3(0.0, 0.0, 0.0);
    return n / len;
}

double median(std::vector<double> v) {
    if (v.empty()) return 0.0;
    const size_t mid = v.size() / 2;
    std::nth_element(v.begin(), v.begin() + static_cast<long>(mid), v.end());
    double m = v[mid];
    if (v.size() % 2 == 0) m = 0.5 * (m + *std::max_element(v.begin(), v.begin() + static_cast<long>(mid)));
    return m;
}

std::string file_stem(const std::string& path) { return std::filesystem::path(path).stem().string(); }

// temos-viz's own BVH export (motion/bvh_export.h): the 21 MMM joints under their display names
// ("Pelvis", "Elbow.L", ...), heels included, so an exported file imports back one to one.
JointMapping make_temos_viz() {
    JointMapping m;
    m.name = "temos-viz";
    for (int j = 0; j < kNumJoints; ++j) m.sources[static_cast<size_t>(j)] = joint(joint_display_name(j));
    return m;
}

}  // namespace

const JointMapping& bandai_namco_mapping() {
    static const JointMapping m = make_bandai();
    return m;
}

const JointMapping& cmu_mapping() {
    static const JointMapping m = make_cmu();
    return m;
}

const std::vector<const JointMapping*>& mapping_presets() {
    static const JointMapping temos_viz = make_temos_viz();
    static const std::vector<const JointMapping*> presets = {&bandai_namco_mapping(), &cmu_mapping(), &temos_viz};
    return presets;
}

const JointMapping* detect_mapping(const BvhMotion& bvh) {
    for (const JointMapping* m : mapping_presets())
        if (missing_joints(bvh, *m).empty()) return m;
    return nullptr;
}

const JointMapping& detect_mapping_or_throw(const BvhMotion& bvh) {
    if (const JointMapping* m = detect_mapping(bvh)) return *m;
    const JointMapping* closest = nullptr;
    std::vector<std::string> closest_missing;
    for (const JointMapping* m : mapping_presets()) {
        std::vector<std::string> missing = missing_joints(bvh, *m);
        if (!closest || missing.size() < closest_missing.size()) {
            closest = m;
            closest_missing = missing;
        }
    }
    throw_input_error(bvh.source, 0,
                      "unknown BVH skeleton: no joint mapping preset fits (closest, '" + closest->name +
                          "', lacks " + join(closest_missing) + "); give a custom joint mapping (JSON)");
}

JointMapping parse_joint_mapping_json(const std::string& text, const std::string& name) {
    nlohmann::json doc;
    try {
        doc = nlohmann::json::parse(text);
    } catch (const nlohmann::json::exception& e) {  // parse_error, and out_of_range for "1e999"
        throw_input_error(name, 0, std::string("not valid JSON: ") + e.what());
    }
    if (!doc.is_object()) throw_input_error(name, 0, "a joint mapping must be a JSON object with a \"joints\" object");
    JointMapping mapping;
    mapping.name = name;
    std::array<bool, kNumJoints> given{};
    for (auto it = doc.begin(); it != doc.end(); ++it)
        if (it.key() != "base" && it.key() != "joints")
            throw_input_error(name, 0, "unknown field '" + it.key() + "' (expected \"base\" and \"joints\")");
    if (doc.contains("base")) {
        const auto& base = doc["base"];
        const JointMapping* preset = nullptr;
        if (base.is_string())
            for (const JointMapping* m : mapping_presets())
                if (m->name == base.get<std::string>()) preset = m;
        if (!preset) throw_input_error(name, 0, "base: expected \"bandai-namco\" or \"cmu\", found " + base.dump());
        mapping.sources = preset->sources;
        given.fill(true);
    }
    if (!doc.contains("joints") || !doc["joints"].is_object())
        throw_input_error(name, 0, "joints: missing, or not an object of MMM code -> BVH joint");
    for (auto it = doc["joints"].begin(); it != doc["joints"].end(); ++it) {
        const std::string field = "joints." + it.key();
        const int j = joint_from_code(it.key());
        if (j < 0) {
            std::string codes;
            for (int k = 0; k < kNumJoints; ++k) codes += std::string(k ? " " : "") + joint_code(k);
            throw_input_error(name, 0, field + ": unknown MMM joint code (expected one of " + codes + ")");
        }
        const nlohmann::json& v = it.value();
        MmmSource s;
        auto name_at = [&](const nlohmann::json& arr, size_t i) {
            if (!arr[i].is_string() || arr[i].get<std::string>().empty())
                throw_input_error(name, 0, field + ": element " + std::to_string(i) + " must be a BVH joint name");
            return arr[i].get<std::string>();
        };
        if (v.is_string() && !v.get<std::string>().empty()) {
            s = {MmmSource::Kind::kJoint, v.get<std::string>(), "", 0.0};
        } else if (v.is_object() && v.size() == 1 && v.contains("lerp")) {
            const auto& a = v["lerp"];
            if (!a.is_array() || a.size() != 3 || !a[2].is_number() || !std::isfinite(a[2].get<double>()))
                throw_input_error(name, 0, field + ".lerp: expected [\"JointA\", \"JointB\", t]");
            s = {MmmSource::Kind::kLerp, name_at(a, 0), name_at(a, 1), a[2].get<double>()};
        } else if (v.is_object() && v.size() == 1 && v.contains("mrot")) {
            const auto& a = v["mrot"];
            if (!a.is_array() || a.size() != 2) throw_input_error(name, 0, field + ".mrot: expected [\"Ankle\", \"Toe\"]");
            s = {MmmSource::Kind::kMrot, name_at(a, 0), name_at(a, 1), 0.0};
        } else {
            throw_input_error(name, 0,
                              field + ": expected a BVH joint name, {\"lerp\": [A, B, t]} or {\"mrot\": [Ankle, Toe]}, found " +
                                  v.dump());
        }
        mapping.sources[j] = s;
        given[j] = true;
    }
    for (int j = 0; j < kNumJoints; ++j)
        if (!given[j])
            throw_input_error(name, 0, std::string("joints.") + joint_code(j) +
                                           ": missing (give all 21 MMM joints, or a \"base\" preset to override)");
    return mapping;
}

JointMapping read_joint_mapping(const std::string& path) { return parse_joint_mapping_json(read_file(path), path); }

std::vector<glm::dvec3> map_bvh_joints(const BvhMotion& bvh, const JointMapping& mapping) {
    struct Resolved {
        MmmSource::Kind kind;
        int a = -1, b = -1;
        double t = 0.0;
    };
    std::array<Resolved, kNumJoints> resolved;
    for (int j = 0; j < kNumJoints; ++j) {
        const MmmSource& s = mapping.sources[j];
        auto find = [&](const std::string& n) {
            const int index = bvh.find_joint(n);
            if (index < 0)
                throw_input_error(mapping.name, 0,
                                  std::string("joints.") + joint_code(j) + ": BVH joint '" + n + "' not found in " +
                                      bvh.source);
            return index;
        };
        resolved[j].kind = s.kind;
        resolved[j].a = find(s.a);
        if (s.kind != MmmSource::Kind::kJoint) resolved[j].b = find(s.b);
        resolved[j].t = s.t;
    }
    const std::vector<glm::dvec3> world = bvh_world_positions(bvh);
    const size_t n = bvh.joints.size();
    std::vector<glm::dvec3> out(static_cast<size_t>(bvh.frames) * kNumJoints);
    for (int f = 0; f < bvh.frames; ++f) {
        const glm::dvec3* w = world.data() + static_cast<size_t>(f) * n;
        glm::dvec3* o = out.data() + static_cast<size_t>(f) * kNumJoints;
        for (int j = 0; j < kNumJoints; ++j) {
            const Resolved& r = resolved[j];
            switch (r.kind) {
                case MmmSource::Kind::kJoint: o[j] = w[r.a]; break;
                case MmmSource::Kind::kLerp: o[j] = w[r.a] + r.t * (w[r.b] - w[r.a]); break;
                case MmmSource::Kind::kMrot: {
                    const glm::dvec3 d = w[r.b] - w[r.a];
                    const double len = glm::length(d);
                    if (len < 1e-12) { o[j] = w[r.a]; break; }
                    const glm::dvec3 u = d / len;
                    o[j] = w[r.a] + len * (kMrotAlongFoot * u + kMrotBelowFoot * down_in_plane(u));
                    break;
                }
            }
        }
    }
    return out;
}

Motion retarget_bvh(const BvhMotion& bvh, const JointMapping& mapping, const RetargetOptions& options,
                    RetargetReport* report) {
    // A bound on what resampling may allocate: 3 hours at 12.5 fps is 135k frames (34 MB).
    const double duration = (bvh.frames - 1) * bvh.frame_time;
    if (duration > kMaxImportSeconds)
        throw_input_error(bvh.source, 0,
                          "the motion lasts " + std::to_string(duration) + " s (Frames x Frame Time); more than " +
                              std::to_string(static_cast<int>(kMaxImportSeconds)) + " s is not supported");
    const std::vector<glm::dvec3> mapped = map_bvh_joints(bvh, mapping);
    const int frames = bvh.frames;
    auto at = [&](int f, int j) { return mapped[static_cast<size_t>(f) * kNumJoints + j]; };

    // Scale from the leg bones (pose-invariant; see retarget.h).
    std::vector<double> legs;
    legs.reserve(static_cast<size_t>(frames));
    for (int f = 0; f < frames; ++f) {
        const double left = glm::length(at(f, kLH) - at(f, kLK)) + glm::length(at(f, kLK) - at(f, kLA));
        const double right = glm::length(at(f, kRH) - at(f, kRK)) + glm::length(at(f, kRK) - at(f, kRA));
        legs.push_back(0.5 * (left + right));
    }
    const double leg = median(legs);
    if (!(leg > 1e-9) || !std::isfinite(leg))
        throw_input_error(bvh.source, 0,
                          "cannot scale the body: the legs mapped by '" + mapping.name + "' have zero length");
    const double scale = kMmmReferenceLegLength / leg;

    // Scale and mirror into the TEMOS frame; recentre on the first frame's root.
    glm::dvec3 shift(0.0);
    if (options.recenter) shift = glm::dvec3(at(0, kRoot).x, 0.0, at(0, kRoot).z);
    Motion motion = make_motion(frames, static_cast<float>(bvh.fps()));
    for (int f = 0; f < frames; ++f)
        for (int j = 0; j < kNumJoints; ++j) {
            const glm::dvec3 p = (at(f, j) - shift) * scale;
            motion.at(f, j) = glm::vec3(static_cast<float>(-p.x), static_cast<float>(p.y), static_cast<float>(p.z));
        }
    for (const glm::vec3& p : motion.joints)
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
            throw_input_error(bvh.source, 0, "joint positions overflow after scaling (values too large)");

    motion.label = file_stem(bvh.source);
    motion.provenance.source = bvh.source;
    motion.provenance.source_fps = bvh.fps();
    motion.provenance.source_frames = bvh.frames;
    if (options.target_fps > 0.0f && std::fabs(motion.fps - options.target_fps) > 1e-6f)
        motion = resample_linear(motion, options.target_fps);
    if (report) {
        report->mapping = mapping.name;
        report->scale = scale;
        report->leg_length = leg;
    }
    return motion;
}

}  // namespace tv
