// Tests of the glTF export: structure, left/right decided geometrically, a round trip (write the
// file, read it back with tinygltf, sample the channels, run FK from the file's own rest pose and
// compare with the input positions), every file kind through the Khronos validator, bad input.
#include "motion/gltf_export.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <glm/gtc/quaternion.hpp>

#include "motion/error.h"
#include "motion/export_frame.h"
#include "motion/file_io.h"
#include "motion/import.h"
#include "motion/motion_info.h"
#include "tests/motion/synthetic_body.h"
#include "tests/test_support.h"

namespace tv {
namespace {

namespace fs = std::filesystem;

template <typename T>
const T* accessor_data(const tinygltf::Model& m, int accessor, size_t* count, int* components) {
    const tinygltf::Accessor& a = m.accessors.at(static_cast<size_t>(accessor));
    const tinygltf::BufferView& v = m.bufferViews.at(static_cast<size_t>(a.bufferView));
    *count = a.count;
    *components = tinygltf::GetNumComponentsInType(static_cast<uint32_t>(a.type));
    return reinterpret_cast<const T*>(m.buffers.at(static_cast<size_t>(v.buffer)).data.data() + v.byteOffset + a.byteOffset);
}

// Sampled local TRS of the 21 joints, read only from the file.
struct FileAnimation {
    std::vector<float> times;
    std::vector<glm::vec3> translation;  // frames x 21 (rest translation where not animated)
    std::vector<glm::quat> rotation;     // frames x 21
};

FileAnimation read_animation(const tinygltf::Model& m, const tinygltf::Animation& anim) {
    FileAnimation out;
    size_t count = 0;
    int comps = 0;
    const float* t = accessor_data<float>(m, anim.samplers.at(0).input, &count, &comps);
    out.times.assign(t, t + count);
    const size_t frames = count;
    out.translation.resize(frames * kNumJoints);
    out.rotation.resize(frames * kNumJoints);
    for (int j = 0; j < kNumJoints; ++j) {
        const tinygltf::Node& n = m.nodes.at(static_cast<size_t>(j));
        const glm::vec3 rest_t = n.translation.empty() ? glm::vec3(0.0f)
                                                       : glm::vec3(n.translation[0], n.translation[1], n.translation[2]);
        const glm::quat rest_r = n.rotation.empty() ? glm::quat(1, 0, 0, 0)
                                                    : glm::quat(float(n.rotation[3]), float(n.rotation[0]), float(n.rotation[1]), float(n.rotation[2]));
        for (size_t f = 0; f < frames; ++f) {
            out.translation[f * kNumJoints + j] = rest_t;
            out.rotation[f * kNumJoints + j] = rest_r;
        }
    }
    for (const tinygltf::AnimationChannel& ch : anim.channels) {
        const tinygltf::AnimationSampler& s = anim.samplers.at(static_cast<size_t>(ch.sampler));
        EXPECT_EQ(s.interpolation, "LINEAR");
        EXPECT_EQ(s.input, anim.samplers.at(0).input);
        const float* v = accessor_data<float>(m, s.output, &count, &comps);
        EXPECT_EQ(count, frames);
        EXPECT_LT(ch.target_node, kNumJoints) << "animated node outside the armature";
        for (size_t f = 0; f < frames; ++f) {
            const size_t i = f * kNumJoints + static_cast<size_t>(ch.target_node);
            if (ch.target_path == "translation") {
                out.translation[i] = glm::vec3(v[3 * f], v[3 * f + 1], v[3 * f + 2]);
            } else if (ch.target_path == "rotation") {
                out.rotation[i] = glm::quat(v[4 * f + 3], v[4 * f], v[4 * f + 1], v[4 * f + 2]);
            } else {
                ADD_FAILURE() << "unexpected channel path " << ch.target_path;
            }
        }
    }
    return out;
}

// World positions of the joints from the sampled file channels, walking the file's node tree.
std::vector<glm::vec3> file_fk(const tinygltf::Model& m, const FileAnimation& a) {
    const size_t frames = a.times.size();
    std::vector<int> parent(m.nodes.size(), -1);
    for (size_t n = 0; n < m.nodes.size(); ++n)
        for (int c : m.nodes[n].children) parent[static_cast<size_t>(c)] = static_cast<int>(n);
    std::vector<glm::vec3> out(frames * kNumJoints);
    for (size_t f = 0; f < frames; ++f) {
        glm::quat wq[kNumJoints];
        for (int j = 0; j < kNumJoints; ++j) {  // parents precede children in MMM order
            const size_t i = f * kNumJoints + j;
            const int p = parent[static_cast<size_t>(j)];
            if (p < 0 || p >= kNumJoints) {  // the root, under the untransformed Armature
                out[i] = a.translation[i];
                wq[j] = a.rotation[i];
            } else {
                out[i] = out[f * kNumJoints + p] + wq[p] * a.translation[i];
                wq[j] = wq[p] * a.rotation[i];
            }
        }
    }
    return out;
}

tinygltf::Model load(const std::string& path) {
    tinygltf::TinyGLTF loader;
    tinygltf::Model model;
    std::string err, warn;
    const bool ok = file_extension(path) == ".glb" ? loader.LoadBinaryFromFile(&model, &err, &warn, path)
                                                   : loader.LoadASCIIFromFile(&model, &err, &warn, path);
    EXPECT_TRUE(ok) << path << ": " << err;
    EXPECT_TRUE(warn.empty()) << warn;
    return model;
}

std::vector<Motion> two_samples() {
    Motion a = test::synthetic_walk(40);
    Motion b = test::synthetic_walk(40, 12.5f, -0.8f);
    b.provenance.seed = 4;
    b.provenance.sample_index = 1;
    a.provenance.sample_index = 0;
    return {a, b};
}

TEST(GltfExport, StructureFollowsTheDesign) {
    const std::vector<Motion> motions = two_samples();
    GltfExportReport report;
    const tinygltf::Model m = build_gltf_model(motions, {}, &report);
    ASSERT_EQ(m.nodes.size(), static_cast<size_t>(kNumJoints + 2));
    for (int j = 0; j < kNumJoints; ++j) {
        EXPECT_EQ(m.nodes[j].name, joint_display_name(j));
        EXPECT_EQ(m.nodes[j].extras.Get("mmm_code").Get<std::string>(), joint_code(j));
    }
    EXPECT_EQ(m.nodes[10].name, "Wrist.R");
    const tinygltf::Node& armature = m.nodes[kNumJoints];
    const tinygltf::Node& body = m.nodes[kNumJoints + 1];
    EXPECT_EQ(armature.name, "Armature");
    EXPECT_EQ(armature.children, std::vector<int>{kRoot});
    EXPECT_TRUE(armature.translation.empty() && armature.rotation.empty() && armature.matrix.empty());
    EXPECT_EQ(body.name, "Body");
    EXPECT_EQ(body.skin, 0);
    EXPECT_EQ(body.mesh, 0);
    EXPECT_TRUE(body.translation.empty() && body.rotation.empty() && body.matrix.empty());
    ASSERT_EQ(m.scenes.size(), 1u);
    EXPECT_EQ(m.scenes[0].nodes, (std::vector<int>{kNumJoints, kNumJoints + 1}));
    ASSERT_EQ(m.skins.size(), 1u);
    EXPECT_EQ(m.skins[0].joints.size(), static_cast<size_t>(kNumJoints));
    EXPECT_EQ(m.meshes[0].primitives.size(), static_cast<size_t>(kNumChains));
    EXPECT_EQ(m.materials.size(), static_cast<size_t>(kNumChains));
    // Orange left arm, dark red right arm.
    EXPECT_GT(m.materials[kLeftArm].pbrMetallicRoughness.baseColorFactor[1], 0.1);
    EXPECT_LT(m.materials[kRightArm].pbrMetallicRoughness.baseColorFactor[1], 0.01);

    ASSERT_EQ(m.animations.size(), 2u);
    for (size_t i = 0; i < 2; ++i) {
        const tinygltf::Animation& a = m.animations[i];
        EXPECT_EQ(a.name, "sample_" + std::to_string(i));
        EXPECT_EQ(a.extras.Get("text").Get<std::string>(), motions[i].provenance.text);
        EXPECT_EQ(a.extras.Get("seed").GetNumberAsInt(), motions[i].provenance.seed);
        EXPECT_DOUBLE_EQ(a.extras.Get("fps").GetNumberAsDouble(), 12.5);
        EXPECT_DOUBLE_EQ(a.extras.Get("fact").GetNumberAsDouble(), 1.0);
        // Root translation + 16 rotations.
        EXPECT_EQ(a.channels.size(), 17u);
        for (const auto& ch : a.channels) EXPECT_NE(ch.target_node, kNumJoints + 1) << "Body must never be animated";
    }
    const FileAnimation fa = read_animation(m, m.animations[0]);
    for (size_t k = 1; k < fa.times.size(); ++k) EXPECT_GT(fa.times[k], fa.times[k - 1]);
    EXPECT_FLOAT_EQ(fa.times.back(), 39 / 12.5f);
    for (size_t i = 0; i < fa.rotation.size(); ++i) EXPECT_NEAR(glm::length(fa.rotation[i]), 1.0f, 1e-5f);
}

// The top of the mesh is the top of the head ball, at the height --info prints (motion_info.h); the
// synthetic body's BUN stands 1.57 m above its heels in the T-pose.
TEST(GltfExport, MeshTopIsTheHeadAtTheHeightInfoPrints) {
    const std::vector<Motion> motions = two_samples();
    const tinygltf::Model m = build_gltf_model(motions, {});
    double top = -1.0;
    for (const tinygltf::Primitive& prim : m.meshes[0].primitives)
        top = std::max(top, m.accessors[prim.attributes.at("POSITION")].maxValues[1]);
    EXPECT_NEAR(top, 0.95 + 0.62 + 2.0 * kDisplayHeadRadius, 1e-4);
    EXPECT_NEAR(exported_height_m(motions[0]), top, 1e-4);
}

TEST(GltfExport, LeftAndRightAreDecidedGeometrically) {
    // Independent of the joint labels: the toes point forward from the ankles, so forward is the
    // mean ankle->toe direction, and a body's left is up x forward. The ".L" joints must be there,
    // and the export must face +Z at the first frame.
    for (float turn : {0.0f, 2.5f}) {
        Motion m = test::synthetic_walk(20, 12.5f, turn);
        // Start facing sideways, to see the export turn it to +Z.
        for (glm::vec3& p : m.joints) p = glm::vec3(p.z, p.y, -p.x);
        const tinygltf::Model model = build_gltf_model({m}, {});
        const std::vector<glm::vec3> pos = file_fk(model, read_animation(model, model.animations[0]));
        const glm::vec3 toes = 0.5f * ((pos[kLF] - pos[kLA]) + (pos[kRF] - pos[kRA]));
        const glm::vec3 forward = glm::normalize(glm::vec3(toes.x, 0, toes.z));
        EXPECT_GT(forward.z, 0.95f) << "not facing +Z at the first frame";
        const glm::vec3 left = glm::cross(glm::vec3(0, 1, 0), forward);
        for (int j = 0; j < kNumJoints; ++j) {
            const float side = glm::dot(pos[j] - pos[kRoot], left);
            const std::string name = model.nodes[j].name;
            if (name.size() > 2 && name.compare(name.size() - 2, 2, ".L") == 0) EXPECT_GT(side, 0.02f) << name;
            if (name.size() > 2 && name.compare(name.size() - 2, 2, ".R") == 0) EXPECT_LT(side, -0.02f) << name;
        }
        // Floor at y = 0: the lowest joint of the clip touches it.
        float lowest = 1e9f;
        const std::vector<glm::vec3> all = file_fk(model, read_animation(model, model.animations[0]));
        for (const glm::vec3& p : all) lowest = std::min(lowest, p.y);
        EXPECT_NEAR(lowest, 0.0f, 0.01f);
    }
}

void expect_round_trip(const std::string& path, const std::vector<Motion>& motions, const GltfExportOptions& options, double bound) {
    const GltfExportReport report = export_gltf(path, motions, options);
    const tinygltf::Model model = load(path);
    const std::vector<Motion> expected = prepare_motions_for_export(motions, options.fps_out);
    ASSERT_EQ(model.animations.size(), motions.size());
    for (size_t i = 0; i < motions.size(); ++i) {
        const FileAnimation fa = read_animation(model, model.animations[i]);
        ASSERT_EQ(fa.times.size(), static_cast<size_t>(expected[i].frames()));
        const float fps = options.fps_out > 0 ? static_cast<float>(options.fps_out) : motions[i].fps;
        for (size_t k = 0; k < fa.times.size(); ++k) EXPECT_NEAR(fa.times[k], k / fps, 1e-5f);
        const FkError e = compare_positions(expected[i].joints, file_fk(model, fa));
        EXPECT_LT(e.max, bound) << path << " animation " << i;
        // The exporter's own report agrees with what a reader gets from the file.
        EXPECT_NEAR(e.max, report.per_motion[i].max, 1e-5) << path;
    }
}

TEST(GltfExport, RoundTripGlbGltfExactAndResampled) {
    const std::string dir = test::make_temp_dir("gltf_round_trip");
    const std::vector<Motion> motions = two_samples();
    // The synthetic body is rigid, so even without --exact FK reproduces it (float precision).
    expect_round_trip(dir + "/walk.glb", motions, {}, 1e-4);
    expect_round_trip(dir + "/walk.gltf", motions, {}, 1e-4);
    expect_round_trip(dir + "/walk_exact.glb", motions, {true, 0}, 1e-4);
    // Resampling interpolates positions linearly, which shortens bones between the original
    // frames by up to a few millimetres; FK keeps the rest lengths, hence the looser bound.
    expect_round_trip(dir + "/walk_30.glb", motions, {false, 30}, 6e-3);
    EXPECT_TRUE(fs::exists(dir + "/walk.bin"));
    // The .gltf is pretty JSON pointing at its .bin.
    const std::string json = read_file(dir + "/walk.gltf");
    EXPECT_NE(json.find("\"uri\": \"walk.bin\""), std::string::npos);
    EXPECT_NE(json.find("\n  "), std::string::npos);
    EXPECT_EQ(json.find("data:application"), std::string::npos);
}

TEST(GltfExport, ExactModeReproducesNonRigidInput) {
    // Bones that stretch over time (as real captures and generated motions do): only exact mode
    // reproduces them.
    Motion m = test::synthetic_walk(30);
    for (int t = 0; t < m.frames(); ++t) m.at(t, kLW) += glm::vec3(0, 0, 10.0f * std::sin(0.5f * t));  // +-10 units = 1.6 cm
    const std::string dir = test::make_temp_dir("gltf_exact");
    expect_round_trip(dir + "/exact.glb", {m}, {true, 0}, 1e-4);
    const GltfExportReport approx = export_gltf(dir + "/approx.glb", {m}, {});
    EXPECT_GT(approx.fk_error.max, 1e-3);
    EXPECT_LT(approx.fk_error.max, 0.02);
}

TEST(GltfExport, KhronosValidatorReportsNoErrorsOrWarnings) {
    const std::string validator_dir = std::string(TEMOS_VIZ_SOURCE_DIR) + "/tests/gltf_validator";
    if (!fs::exists(validator_dir + "/node_modules/gltf-validator"))
        GTEST_SKIP() << "skipped: gltf-validator not installed (run: cd tests/gltf_validator && npm ci)";
    if (test::run_command("node --version") != 0) GTEST_SKIP() << "skipped: node not found";
    const std::string dir = test::make_temp_dir("gltf_validator");
    std::vector<Motion> motions = two_samples();
    Motion one_frame = test::synthetic_walk(1);
    struct Case {
        std::string file;
        std::vector<Motion> motions;
        GltfExportOptions options;
    };
    const std::vector<Case> cases = {
        {"one.glb", {motions[0]}, {}},
        {"samples.glb", motions, {}},
        {"samples.gltf", motions, {}},
        {"exact.glb", motions, {true, 0}},
        {"exact.gltf", {motions[1]}, {true, 0}},
        {"fps24.glb", motions, {false, 24}},
        {"fps25.glb", {motions[0]}, {false, 25}},
        {"fps30.gltf", motions, {true, 30}},
        {"single_frame.glb", {one_frame}, {}},
    };
    std::string files;
    for (const Case& c : cases) {
        export_gltf(dir + "/" + c.file, c.motions, c.options);
        files += " " + dir + "/" + c.file;
    }
    // One node process for all files (its start-up dominates the run time).
    std::string output;
    const int rc = test::run_command("node " + validator_dir + "/validate.mjs" + files, &output);
    std::printf("%s", output.c_str());
    EXPECT_EQ(rc, 0) << output;
    for (const Case& c : cases)
        EXPECT_NE(output.find(c.file + ": 0 errors, 0 warnings"), std::string::npos) << c.file << " not validated:\n" << output;
}

// Real captures: every Bandai Namco clip of dataset 1, imported (retargeted to MMM at 12.5 fps),
// exported to GLB, read back and re-posed from the file. Bone lengths of retargeted captures vary
// over time, so without --exact the error is the deviation from the median skeleton; with
// --exact the file reproduces the input.
TEST(GltfExport, RoundTripOnBandaiClips) {
    const std::string data = test::bandai_data_dir(1);
    TV_REQUIRE_DATA(data, "Bandai Namco dataset 1");
    const std::vector<std::string> clips = test::list_files(data, ".bvh");
    ASSERT_FALSE(clips.empty());
    const std::string dir = test::make_temp_dir("bandai");
    for (bool exact : {false, true}) {
        std::array<double, kNumJoints> sum{}, max{};
        double total = 0.0, worst = 0.0;
        std::string worst_clip;
        size_t frames = 0;
        std::vector<double> knee_forward, toe_forward;
        for (const std::string& clip : clips) {
            const Motion m = load_motion_file(clip);
            const std::string out = dir + (exact ? "/exact.glb" : "/clip.glb");
            export_gltf(out, {m}, {exact, 0});
            const tinygltf::Model model = load(out);
            const std::vector<Motion> expected = prepare_motions_for_export({m}, 0);
            const std::vector<glm::vec3> pos = file_fk(model, read_animation(model, model.animations[0]));
            const FkError e = compare_positions(expected[0].joints, pos);
            // Left and right on real captures, from anatomy: a body's facing follows from its
            // labels (across = left - right joints, forward = across x up), and in that frame knees
            // bend forward and toes point forward. With left and right swapped (a mirror error)
            // the labelled facing turns around and both tests fail. Knees are averaged over the
            // clip weighted by how much they bend, toes by how flat the foot is.
            Motion posed = make_motion(m.frames(), m.fps);
            posed.joints = pos;
            auto horizontal = [](glm::vec3 v) { return glm::vec3(v.x, 0.0f, v.z); };
            double knees = 0.0, toes = 0.0;
            for (int t = 0; t < m.frames(); ++t) {
                const glm::vec3* p = &pos[static_cast<size_t>(t) * kNumJoints];
                const glm::vec3 facing = display_facing(posed, t);
                for (int side = 0; side < 2; ++side) {
                    const int hip = side ? kRH : kLH, knee = side ? kRK : kLK, ankle = side ? kRA : kLA, toe = side ? kRF : kLF;
                    knees += glm::dot(horizontal(p[knee] - 0.5f * (p[hip] + p[ankle])), facing);
                    const glm::vec3 foot = p[toe] - p[ankle];
                    const float flatness = glm::length(horizontal(foot)) / glm::length(foot);
                    toes += flatness * flatness * glm::dot(horizontal(foot), facing);
                }
            }
            knee_forward.push_back(knees / (2.0 * m.frames()));
            toe_forward.push_back(toes / (2.0 * m.frames()));
            EXPECT_GT(knees, 0.0) << clip << ": knees bend backwards in the labelled facing";
            EXPECT_GT(display_facing(posed, 0).z, 0.99f) << clip << ": not facing +Z at the first frame";
            const size_t n = static_cast<size_t>(m.frames());
            for (int j = 0; j < kNumJoints; ++j) {
                sum[j] += e.joint_mean[j] * static_cast<double>(n);
                max[j] = std::max(max[j], e.joint_max[j]);
            }
            total += e.mean * static_cast<double>(n);
            frames += n;
            if (e.max > worst) {
                worst = e.max;
                worst_clip = fs::path(clip).filename().string();
            }
        }
        std::printf("Bandai Namco 1, %zu clips, %zu frames, %s: FK error mean %.3f cm, max %.3f cm (%s)\n", clips.size(), frames,
                    exact ? "--exact" : "rotations only", 100.0 * total / static_cast<double>(frames), 100.0 * worst, worst_clip.c_str());
        const size_t toes_ok = std::count_if(toe_forward.begin(), toe_forward.end(), [](double v) { return v > 0.0; });
        std::printf("  anatomy: knees bend forward in %zu/%zu clips (min %.2f cm), toes point forward in %zu/%zu\n",
                    static_cast<size_t>(std::count_if(knee_forward.begin(), knee_forward.end(), [](double v) { return v > 0.0; })),
                    clips.size(), 100.0 * *std::min_element(knee_forward.begin(), knee_forward.end()), toes_ok, clips.size());
        // Toes are noisier (a runner's swinging foot points backwards), so a large majority suffices.
        EXPECT_GT(toes_ok, clips.size() * 9 / 10);
        std::printf("  %-11s %9s %9s\n", "joint", "mean cm", "max cm");
        for (int j = 0; j < kNumJoints; ++j)
            std::printf("  %-11s %9.3f %9.3f\n", joint_display_name(j), 100.0 * sum[j] / static_cast<double>(frames), 100.0 * max[j]);
        // The last clip's file through the Khronos validator too (real data, both modes).
        const std::string validator_dir = std::string(TEMOS_VIZ_SOURCE_DIR) + "/tests/gltf_validator";
        if (fs::exists(validator_dir + "/node_modules/gltf-validator")) {
            std::string output;
            EXPECT_EQ(test::run_command("node " + validator_dir + "/validate.mjs " + dir + (exact ? "/exact.glb" : "/clip.glb"), &output), 0)
                << output;
            std::printf("%s", output.c_str());
        }
        if (exact) {
            EXPECT_LT(worst, 1e-4);
        } else {
            // Documented bounds (README): mean under 0.5 cm, max under 10 cm. The large errors are
            // at the shoulders: MMM has no clavicle, so a shrug moves LS/RS relative to the neck
            // frame, which one rotation at BLN cannot follow (the arm then follows translated).
            EXPECT_LT(total / static_cast<double>(frames), 0.005);
            EXPECT_LT(worst, 0.10);
        }
    }
}

// The two CMU clips of the shared fixtures (a second skeleton, 120 fps, dancing and jumping).
TEST(GltfExport, RoundTripOnCmuClips) {
    const std::string data = test::shared_data_dir();
    TV_REQUIRE_DATA(data, "shared data (CMU fixtures)");
    for (const std::string& clip : test::list_files(data + "/fixtures/cmu", ".bvh")) {
        const Motion m = load_motion_file(clip);
        const std::string dir = test::make_temp_dir("cmu");
        for (bool exact : {false, true}) {
            const std::string out = dir + (exact ? "/exact.glb" : "/clip.glb");
            export_gltf(out, {m}, {exact, 0});
            const tinygltf::Model model = load(out);
            const std::vector<Motion> expected = prepare_motions_for_export({m}, 0);
            const FkError e = compare_positions(expected[0].joints, file_fk(model, read_animation(model, model.animations[0])));
            std::printf("%s (%d frames)%s: FK error mean %.3f cm, max %.3f cm\n", fs::path(clip).filename().c_str(), m.frames(),
                        exact ? " --exact" : "", 100 * e.mean, 100 * e.max);
            EXPECT_LT(e.max, exact ? 1e-4 : 0.10);
            EXPECT_LT(e.mean, exact ? 1e-5 : 0.01);
        }
    }
}

TEST(GltfExport, BadInputThrowsAndWritesNothing) {
    const std::string dir = test::make_temp_dir("gltf_bad");
    Motion nan = test::synthetic_walk(10);
    nan.at(3, kRK).x = std::nanf("");
    EXPECT_THROW(export_gltf(dir + "/nan.glb", {nan}, {}), InputError);
    EXPECT_THROW(export_gltf(dir + "/empty.glb", {make_motion(0, 12.5f)}, {}), InputError);
    EXPECT_THROW(export_gltf(dir + "/none.glb", {}, {}), InputError);
    Motion zero = test::synthetic_walk(10);
    zero.at(5, kLK) = zero.at(5, kLH);
    EXPECT_THROW(export_gltf(dir + "/zero.gltf", {zero}, {}), InputError);
    EXPECT_THROW(export_gltf(dir + "/walk.fbx", {test::synthetic_walk(10)}, {}), InputError);
    EXPECT_THROW(export_gltf(dir + "/missing/walk.glb", {test::synthetic_walk(10)}, {}), InputError);
    EXPECT_TRUE(fs::is_empty(dir)) << "a failed export left a file behind";
}

}  // namespace
}  // namespace tv
