// Tests of BVH -> MMM retargeting (motion/retarget.h): preset detection, the MMM Mrot placement,
// the scale, custom JSON mappings and their errors, and that left and right come out right: in
// the canonical frame of the official features the right hip/shoulder are at +X and the body
// faces +Z (a mirror image would face -Z), on the real Bandai Namco and CMU skeletons.
#include "motion/retarget.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "motion/error.h"
#include "motion/features.h"
#include "tests/test_support.h"

namespace tv {
namespace {

std::string bandai_clip(const std::string& name) {
    const std::string dir = test::bandai_data_dir(1);
    return dir.empty() ? "" : dir + "/" + name;
}

std::string cmu_clip(const std::string& name) {
    const std::string dir = test::shared_data_dir();
    return dir.empty() ? "" : dir + "/fixtures/cmu/" + name;
}

// A tiny 21-joint-capable skeleton: every MMM joint is one BVH joint of a 3-channel root.
std::string tiny_bvh(const std::vector<std::pair<std::string, glm::dvec3>>& joints) {
    std::string text = "HIERARCHY\nROOT Base\n{\n OFFSET 0 0 0\n CHANNELS 3 Xposition Yposition Zposition\n";
    for (const auto& [name, p] : joints)
        text += " JOINT " + name + "\n {\n  OFFSET " + std::to_string(p.x) + " " + std::to_string(p.y) + " " +
                std::to_string(p.z) + "\n  CHANNELS 3 Zrotation Xrotation Yrotation\n }\n";
    text += "}\nMOTION\nFrames: 1\nFrame Time: 0.08\n0 0 0";
    for (size_t i = 0; i < joints.size(); ++i) text += " 0 0 0";
    return text + "\n";
}

// Canonical frame (features forward + inverse): right side at +X, facing +Z.
struct Orientation {
    double right_hip_x, left_hip_x, right_shoulder_x, left_shoulder_x;
    double toes_ahead;  // mean over frames and feet of (toe - ankle).z in the per-frame heading frame
};

Orientation canonical_orientation(const Motion& m) {
    const Motion c = canonicalise_motion(m);
    Orientation o{};
    o.right_hip_x = c.at(0, kRH).x - c.at(0, kRoot).x;
    o.left_hip_x = c.at(0, kLH).x - c.at(0, kRoot).x;
    o.right_shoulder_x = c.at(0, kRS).x - c.at(0, kRoot).x;
    o.left_shoulder_x = c.at(0, kLS).x - c.at(0, kRoot).x;
    // Per frame, in the local heading frame of the features (dims 1..60 = joints 1..20).
    const Features f = motion_to_features(m);
    double sum = 0;
    for (int t = 0; t < f.frames; ++t) {
        auto z = [&](int j) { return f.at(t, kFeatLocalJoints + 3 * (j - 1) + 2); };
        sum += (z(kLF) - z(kLA)) + (z(kRF) - z(kRA));
    }
    o.toes_ahead = sum / (2.0 * f.frames);
    return o;
}

// The orientation both real skeletons must come out with: right hip and shoulder at +X, left at
// -X, toes ahead (+Z) of the ankles.
void expect_right_at_plus_x_facing_plus_z(const Orientation& o) {
    EXPECT_GT(o.right_hip_x, 20.0);
    EXPECT_LT(o.left_hip_x, -20.0);
    EXPECT_GT(o.right_shoulder_x, 50.0);
    EXPECT_LT(o.left_shoulder_x, -50.0);
    EXPECT_GT(o.toes_ahead, 30.0);
}

// Median over frames of the root's height above the motion's soft-min floor.
double median_root_height(const Motion& m) {
    const double floor = soft_min_floor(m);
    std::vector<double> h;
    for (int t = 0; t < m.frames(); ++t) h.push_back(m.at(t, kRoot).y - floor);
    std::nth_element(h.begin(), h.begin() + static_cast<long>(h.size() / 2), h.end());
    return h[h.size() / 2];
}

TEST(Retarget, PresetsAreDetectedFromJointNames) {
    const std::string b = bandai_clip("dataset-1_walk_normal_001.bvh");
    TV_REQUIRE_DATA(b, "Bandai Namco dataset 1");
    EXPECT_EQ(detect_mapping(read_bvh(b)), &bandai_namco_mapping());
    const std::string c = cmu_clip("131_02.bvh");
    TV_REQUIRE_DATA(c, "CMU fixture");
    EXPECT_EQ(detect_mapping(read_bvh(c)), &cmu_mapping());
}

TEST(Retarget, UnknownSkeletonNamesTheClosestPresetAndMissingJoints) {
    const BvhMotion bvh = parse_bvh(tiny_bvh({{"Hips", {0, 1, 0}}, {"Spine", {0, 2, 0}}}), "odd.bvh");
    EXPECT_EQ(detect_mapping(bvh), nullptr);
    try {
        detect_mapping_or_throw(bvh);
        FAIL() << "no error";
    } catch (const InputError& e) {
        const std::string msg = e.what();
        EXPECT_EQ(msg.rfind("odd.bvh: unknown BVH skeleton", 0), 0u) << msg;
        EXPECT_NE(msg.find("'bandai-namco'"), std::string::npos) << msg;
        EXPECT_NE(msg.find("Chest"), std::string::npos) << msg;
    }
}

// The MMM reference foot: ankle 39 above the floor, toe joint 80.1 in front and 18.7 lower;
// Mrot must land 23.8 in front of and 18.7 below the ankle, as in mmm-reference-model.xml.
TEST(Retarget, MrotReproducesTheMmmReferenceFoot) {
    std::vector<std::pair<std::string, glm::dvec3>> joints;
    const JointMapping& preset = bandai_namco_mapping();
    std::vector<std::string> names;
    for (const MmmSource& s : preset.sources)
        for (const std::string& n : {s.a, s.b})
            if (!n.empty() && std::find(names.begin(), names.end(), n) == names.end()) names.push_back(n);
    for (const std::string& n : names) {
        glm::dvec3 p(0, 50, 0);
        if (n == "Foot_L") p = {10, 39, 0};
        if (n == "Toes_L") p = {10, 39 - 18.7, 80.1};
        if (n == "Foot_R") p = {-10, 39, 0};
        if (n == "Toes_R") p = {-10 + 80.1, 39 - 18.7, 0};  // a foot pointing along +X
        joints.push_back({n, p});
    }
    const BvhMotion bvh = parse_bvh(tiny_bvh(joints), "foot.bvh");
    const std::vector<glm::dvec3> mapped = map_bvh_joints(bvh, preset);
    EXPECT_NEAR(mapped[kLMrot].x, 10.0, 1e-3);
    EXPECT_NEAR(mapped[kLMrot].y, 39.0 - 18.7, 0.05);
    EXPECT_NEAR(mapped[kLMrot].z, 23.8, 0.05);
    EXPECT_NEAR(mapped[kRMrot].x, -10.0 + 23.8, 0.05);
    EXPECT_NEAR(mapped[kRMrot].y, 39.0 - 18.7, 0.05);
    EXPECT_NEAR(mapped[kRMrot].z, 0.0, 1e-3);
    // BT is halfway between Chest and Neck (both at (0,50,0) here) and LF is the toe itself.
    EXPECT_NEAR(mapped[kLF].z, 80.1, 1e-6);
}

TEST(Retarget, BandaiWalkIsScaledOrientedAndResampled) {
    const std::string path = bandai_clip("dataset-1_walk_normal_001.bvh");
    TV_REQUIRE_DATA(path, "Bandai Namco dataset 1");
    const BvhMotion bvh = read_bvh(path);
    RetargetReport report;
    const Motion m = retarget_bvh(bvh, bandai_namco_mapping(), {}, &report);
    EXPECT_EQ(report.mapping, "bandai-namco");
    EXPECT_NEAR(report.leg_length, 39.0811 + 40.9854, 0.01);  // the file's thigh + shank, cm
    EXPECT_NEAR(report.scale, kMmmReferenceLegLength / report.leg_length, 1e-9);
    EXPECT_FLOAT_EQ(m.fps, 12.5f);
    // 195 frames at 30 fps last 194/30 = 6.47 s: floor(6.47 * 12.5) + 1 = 81 frames.
    EXPECT_EQ(m.frames(), 81);
    EXPECT_EQ(m.provenance.source_frames, 195);
    EXPECT_NEAR(m.provenance.source_fps, 30.0, 1e-3);
    EXPECT_EQ(m.label, "dataset-1_walk_normal_001");
    // Recentred: the first root above the origin.
    EXPECT_NEAR(m.at(0, kRoot).x, 0.0f, 1e-3);
    EXPECT_NEAR(m.at(0, kRoot).z, 0.0f, 1e-3);
    // The scaled legs have the MMM length in every frame (rigid bones) at the source rate; linear
    // resampling to 12.5 fps interpolates positions, which shortens moving bones a little (chords).
    RetargetOptions native;
    native.target_fps = 0.0f;
    const Motion n = retarget_bvh(bvh, bandai_namco_mapping(), native);
    for (int t = 0; t < n.frames(); ++t) {
        const double leg = glm::length(n.at(t, kLH) - n.at(t, kLK)) + glm::length(n.at(t, kLK) - n.at(t, kLA));
        ASSERT_NEAR(leg, kMmmReferenceLegLength, 0.01) << "frame " << t;
    }
    for (int t = 0; t < m.frames(); ++t) {
        const double leg = glm::length(m.at(t, kLH) - m.at(t, kLK)) + glm::length(m.at(t, kLK) - m.at(t, kLA));
        ASSERT_NEAR(leg, kMmmReferenceLegLength, 0.01 * kMmmReferenceLegLength) << "frame " << t;
    }
    // Standing root height about 540 (the KIT feature mean is 543): median over the walk.
    const double root_height = median_root_height(m);
    std::printf("Bandai walk: scale %.4f MMM units per cm, median root height %.1f units\n", report.scale, root_height);
    EXPECT_GT(root_height, 500.0);
    EXPECT_LT(root_height, 580.0);

    // Left/right and facing, in the features' canonical frame.
    const Orientation o = canonical_orientation(m);
    expect_right_at_plus_x_facing_plus_z(o);
    // A forward walk: positive forward velocity (dim 63) as in the official statistics (+19.5).
    const Features f = motion_to_features(m);
    double vz = 0, vx = 0;
    for (int t = 1; t < f.frames; ++t) {
        vz += f.at(t, kFeatVelZ);
        vx += f.at(t, kFeatVelX);
    }
    vz /= f.frames - 1;
    vx /= f.frames - 1;
    EXPECT_GT(vz, 20.0);
    EXPECT_LT(std::fabs(vx), 0.2 * vz);
}

// The same test must fail for a mapping with left and right swapped (a mirror image): the body
// would then face -Z in the canonical frame. This is what makes the orientation test meaningful.
TEST(Retarget, SwappedSidesAreDetectedAsMirrorImage) {
    const std::string path = bandai_clip("dataset-1_walk_normal_001.bvh");
    TV_REQUIRE_DATA(path, "Bandai Namco dataset 1");
    JointMapping swapped = bandai_namco_mapping();
    for (int j = 0; j < kNumJoints; ++j) swapped.sources[j] = bandai_namco_mapping().sources[joint_mirror(j)];
    const Motion m = retarget_bvh(read_bvh(path), swapped);
    const Orientation o = canonical_orientation(m);
    EXPECT_GT(o.right_hip_x, 0.0);  // the heading still puts "right" at +X...
    EXPECT_LT(o.toes_ahead, -30.0);  // ...but the toes now point backwards
}

TEST(Retarget, CmuClipsAreScaledAndOriented) {
    for (const char* name : {"131_02.bvh", "131_03.bvh"}) {
        SCOPED_TRACE(name);
        const std::string path = cmu_clip(name);
        TV_REQUIRE_DATA(path, "CMU fixture");
        const BvhMotion bvh = read_bvh(path);
        RetargetReport report;
        const Motion m = retarget_bvh(bvh, cmu_mapping(), {}, &report);
        // The CMU conversion's units: thigh + shank about 14.2 units for this subject (~0.8 m), so
        // one unit is ~5.6 cm (CMU's length unit, 1/0.45 inch).
        EXPECT_NEAR(report.leg_length, 14.2, 0.3);
        EXPECT_NEAR(m.fps, 12.5f, 1e-6);
        EXPECT_EQ(m.provenance.source_frames, bvh.frames);
        const Orientation o = canonical_orientation(m);
        expect_right_at_plus_x_facing_plus_z(o);
        // Root height above the floor: the MMM root is level with the hips.
        const double root_height = median_root_height(m);
        std::printf("%s: %d frames at 12.5 fps, scale %.3f, median root height %.1f\n", name, m.frames(), report.scale,
                    root_height);
        EXPECT_GT(root_height, 450.0);
        EXPECT_LT(root_height, 600.0);
    }
}

// Imported Bandai motions are distributed like the KIT training data: pooled over all 174 clips
// of dataset 1, the mean of each feature normalised with the official kit-mmm-xyz statistics is
// within a fraction of a std of 0 for most dimensions. (The exceptions are the hips' sideways
// offsets: the Bandai pelvis is narrower, ~80 vs 104 units, and the official std is only 5.1.)
TEST(Retarget, PooledBandaiFeaturesMatchTheOfficialStatistics) {
    const std::string dir = test::bandai_data_dir(1);
    TV_REQUIRE_DATA(dir, "Bandai Namco dataset 1");
    std::vector<double> sum(kNumFeatures, 0.0);
    long long frames = 0;
    for (const std::string& path : test::list_files(dir, ".bvh")) {
        Features f = motion_to_features(retarget_bvh(read_bvh(path), bandai_namco_mapping()));
        normalise_features(f);
        for (int t = 0; t < f.frames; ++t)
            for (int d = 0; d < kNumFeatures; ++d) sum[d] += f.at(t, d);
        frames += f.frames;
    }
    int within_one = 0;
    double worst = 0.0;
    for (int d = 0; d < kNumFeatures; ++d) {
        const double z = sum[d] / static_cast<double>(frames);
        if (std::fabs(z) <= 1.0) ++within_one;
        worst = std::max(worst, std::fabs(z));
    }
    const double root_z = sum[kFeatRootHeight] / static_cast<double>(frames);
    std::printf("%lld frames: %d of 64 feature means within 1 official std, worst %.2f; root height %.2f std\n", frames,
                within_one, worst, root_z);
    EXPECT_GE(within_one, 58);
    EXPECT_LT(worst, 3.0);
    EXPECT_LT(std::fabs(root_z), 0.5);  // the scale: root height like KIT's (543 +- 102)
}

TEST(Retarget, KeepsSourceRateWhenAsked) {
    const std::string path = cmu_clip("131_02.bvh");
    TV_REQUIRE_DATA(path, "CMU fixture");
    RetargetOptions options;
    options.target_fps = 0.0f;
    options.recenter = false;
    const BvhMotion bvh = read_bvh(path);
    const Motion m = retarget_bvh(bvh, cmu_mapping(), options);
    EXPECT_EQ(m.frames(), 1247);
    EXPECT_NEAR(m.fps, 120.0f, 0.01f);
    // Not recentred: the first root is the file's, scaled and mirrored (x -> -x).
    const std::vector<glm::dvec3> raw = map_bvh_joints(bvh, cmu_mapping());
    RetargetReport r;
    retarget_bvh(bvh, cmu_mapping(), options, &r);
    EXPECT_NEAR(m.at(0, kRoot).x, -raw[0].x * r.scale, 1e-3);
    EXPECT_NEAR(m.at(0, kRoot).z, raw[0].z * r.scale, 1e-3);
}

TEST(Retarget, JsonMappingEqualsPresetAndOverridesWork) {
    const std::string path = bandai_clip("dataset-1_walk_normal_001.bvh");
    TV_REQUIRE_DATA(path, "Bandai Namco dataset 1");
    const BvhMotion bvh = read_bvh(path);
    // The full preset spelled out in JSON.
    std::string json = "{\"joints\": {";
    const JointMapping& preset = bandai_namco_mapping();
    for (int j = 0; j < kNumJoints; ++j) {
        const MmmSource& s = preset.sources[j];
        json += std::string(j ? ", " : "") + "\"" + joint_code(j) + "\": ";
        if (s.kind == MmmSource::Kind::kJoint) json += "\"" + s.a + "\"";
        if (s.kind == MmmSource::Kind::kLerp) json += "{\"lerp\": [\"" + s.a + "\", \"" + s.b + "\", 0.5]}";
        if (s.kind == MmmSource::Kind::kMrot) json += "{\"mrot\": [\"" + s.a + "\", \"" + s.b + "\"]}";
    }
    json += "}}";
    const JointMapping custom = parse_joint_mapping_json(json, "full.json");
    const Motion a = retarget_bvh(bvh, preset), b = retarget_bvh(bvh, custom);
    ASSERT_EQ(a.joints.size(), b.joints.size());
    for (size_t i = 0; i < a.joints.size(); ++i) ASSERT_EQ(a.joints[i], b.joints[i]);
    // An override on top of a base: BUN from Head to Neck moves the head joint down.
    const JointMapping over = parse_joint_mapping_json(R"({"base": "bandai-namco", "joints": {"BUN": "Neck"}})", "o.json");
    const Motion c = retarget_bvh(bvh, over);
    EXPECT_LT(c.at(0, kBUN).y, a.at(0, kBUN).y - 10.0f);
    EXPECT_EQ(c.at(0, kBLN), c.at(0, kBUN));
}

TEST(Retarget, JsonMappingErrorsNameTheField) {
    struct Case {
        const char* json;
        const char* contains;
    };
    const Case cases[] = {
        {"[1, 2]", "map.json: a joint mapping must be a JSON object"},
        {"{\"joints\": {\"root\": \"Hips\"", "map.json: not valid JSON"},
        {R"({"base": "cmu", "joints": {"BT": {"lerp": ["Chest2", "Neck", 1e999]}}})", "map.json: not valid JSON"},
        {R"({"base": "bandai-namco", "joints": {"XY": "Hips"}})", "map.json: joints.XY: unknown MMM joint code"},
        {R"({"base": "bandai-namco", "joints": {"LK": 3}})", "map.json: joints.LK: expected a BVH joint name"},
        {R"({"base": "bandai-namco", "joints": {"BT": {"lerp": ["Chest", "Neck"]}}})", "map.json: joints.BT.lerp"},
        {R"({"base": "bandai-namco", "joints": {"LMrot": {"mrot": ["Foot_L"]}}})", "map.json: joints.LMrot.mrot"},
        {R"({"base": "nope", "joints": {}})", "map.json: base: expected"},
        {R"({"base": "cmu", "joints": {}, "extra": 1})", "map.json: unknown field 'extra'"},
        {R"({"base": "cmu"})", "map.json: joints: missing"},
        {R"({"joints": {"root": "Hips"}})", "map.json: joints.BP: missing"},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.json);
        try {
            parse_joint_mapping_json(c.json, "map.json");
            ADD_FAILURE() << "no error";
        } catch (const InputError& e) {
            EXPECT_NE(std::string(e.what()).find(c.contains), std::string::npos) << e.what();
        }
    }
    // Unknown BVH joint names are reported when the mapping meets a file.
    const JointMapping m = parse_joint_mapping_json(R"({"base": "bandai-namco", "joints": {"LK": "Knee_L"}})", "map.json");
    const BvhMotion bvh = parse_bvh(tiny_bvh({{"Hips", {0, 1, 0}}}), "tiny.bvh");
    try {
        map_bvh_joints(bvh, m);
        ADD_FAILURE() << "no error";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("map.json: joints.BP: BVH joint 'Spine' not found in tiny.bvh"), std::string::npos) << e.what();
    }
    const std::string b = bandai_clip("dataset-1_walk_normal_001.bvh");
    TV_REQUIRE_DATA(b, "Bandai Namco dataset 1");
    try {
        map_bvh_joints(read_bvh(b), m);
        ADD_FAILURE() << "no error";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("map.json: joints.LK: BVH joint 'Knee_L' not found in"), std::string::npos)
            << e.what();
    }
}

}  // namespace
}  // namespace tv
