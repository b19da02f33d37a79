// gltf_export.cpp: the glTF model of an export, and its GLB / glTF+bin serialisation.
// The only translation unit with TINYGLTF_IMPLEMENTATION.
#define TINYGLTF_IMPLEMENTATION
#include "motion/gltf_export.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <sstream>

#include <glm/geometric.hpp>
#include <nlohmann/json.hpp>

#include "motion/display_transform.h"
#include "motion/error.h"
#include "motion/export_frame.h"
#include "motion/file_io.h"
#include "motion/output_transaction.h"

namespace tv {
namespace {

constexpr int kArrayBuffer = 34962;         // vertex attributes
constexpr int kElementArrayBuffer = 34963;  // indices

// Chain colours of the paper's figures, sRGB; glTF wants linear base colours.
constexpr float kChainSrgb[kNumChains][3] = {
    {0.05f, 0.05f, 0.05f},  // spine: black (not pure black, so shading stays visible)
    {1.00f, 0.55f, 0.00f},  // left arm: orange
    {0.55f, 0.00f, 0.00f},  // right arm: dark red
    {0.00f, 0.35f, 0.85f},  // left leg: blue
    {0.00f, 0.55f, 0.55f},  // right leg: teal
};
constexpr const char* kChainMaterialNames[kNumChains] = {"Spine", "LeftArm", "RightArm", "LeftLeg", "RightLeg"};

double srgb_to_linear(float c) {
    return c <= 0.04045f ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}

// Stick-figure sizes in metres (the export frame is metric; the body is 1.7 m tall); the head ball
// is display_transform.h's.
constexpr float kBoneRadius = 0.014f;
constexpr float kJointRadius = 0.024f;

// Appends typed arrays to the single buffer, one buffer view per accessor.
class BufferWriter {
public:
    explicit BufferWriter(tinygltf::Model& model) : model_(model) {
        if (model_.buffers.empty()) model_.buffers.emplace_back();
    }

    int view(const void* data, size_t bytes, int target) {
        std::vector<unsigned char>& buf = model_.buffers[0].data;
        while (buf.size() % 4 != 0) buf.push_back(0);
        tinygltf::BufferView v;
        v.buffer = 0;
        v.byteOffset = buf.size();
        v.byteLength = bytes;
        v.target = target;
        const auto* p = static_cast<const unsigned char*>(data);
        buf.insert(buf.end(), p, p + bytes);
        model_.bufferViews.push_back(v);
        return static_cast<int>(model_.bufferViews.size() - 1);
    }

    // Float accessor of `components` per element (1, 3, 4 or 16); min/max from the stored floats
    // themselves so that they match bit for bit (the validator compares them exactly).
    int floats(const std::vector<float>& values, int components, int target, bool with_bounds, const std::string& name = "") {
        const int v = view(values.data(), values.size() * sizeof(float), target);
        tinygltf::Accessor a;
        a.bufferView = v;
        a.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
        a.count = values.size() / static_cast<size_t>(components);
        a.type = components == 1 ? TINYGLTF_TYPE_SCALAR
               : components == 3 ? TINYGLTF_TYPE_VEC3
               : components == 4 ? TINYGLTF_TYPE_VEC4
                                 : TINYGLTF_TYPE_MAT4;
        a.name = name;
        if (with_bounds) {
            a.minValues.assign(static_cast<size_t>(components), std::numeric_limits<double>::infinity());
            a.maxValues.assign(static_cast<size_t>(components), -std::numeric_limits<double>::infinity());
            for (size_t i = 0; i < values.size(); ++i) {
                const size_t c = i % static_cast<size_t>(components);
                a.minValues[c] = std::min(a.minValues[c], static_cast<double>(values[i]));
                a.maxValues[c] = std::max(a.maxValues[c], static_cast<double>(values[i]));
            }
        }
        model_.accessors.push_back(a);
        return static_cast<int>(model_.accessors.size() - 1);
    }

    int ubyte4(const std::vector<uint8_t>& values) {
        const int v = view(values.data(), values.size(), kArrayBuffer);
        tinygltf::Accessor a;
        a.bufferView = v;
        a.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE;
        a.count = values.size() / 4;
        a.type = TINYGLTF_TYPE_VEC4;
        model_.accessors.push_back(a);
        return static_cast<int>(model_.accessors.size() - 1);
    }

    int indices(const std::vector<uint16_t>& values) {
        const int v = view(values.data(), values.size() * sizeof(uint16_t), kElementArrayBuffer);
        tinygltf::Accessor a;
        a.bufferView = v;
        a.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT;
        a.count = values.size();
        a.type = TINYGLTF_TYPE_SCALAR;
        model_.accessors.push_back(a);
        return static_cast<int>(model_.accessors.size() - 1);
    }

private:
    tinygltf::Model& model_;
};

// One primitive's geometry: every vertex bound to exactly one joint with weight 1.
struct Geometry {
    std::vector<glm::vec3> positions, normals;
    std::vector<uint8_t> joints;
    std::vector<uint16_t> indices;

    uint16_t vertex(const glm::vec3& p, const glm::vec3& n, int joint) {
        positions.push_back(p);
        normals.push_back(glm::normalize(n));
        joints.insert(joints.end(), {static_cast<uint8_t>(joint), 0, 0, 0});
        return static_cast<uint16_t>(positions.size() - 1);
    }
    // A triangle wound counter-clockwise seen from outside, `inside` being a point within the shape.
    void triangle(uint16_t a, uint16_t b, uint16_t c, const glm::vec3& inside) {
        const glm::vec3 n = glm::cross(positions[b] - positions[a], positions[c] - positions[a]);
        const glm::vec3 centroid = (positions[a] + positions[b] + positions[c]) / 3.0f;
        if (glm::dot(n, centroid - inside) < 0.0f) std::swap(b, c);
        indices.insert(indices.end(), {a, b, c});
    }
};

// Orthonormal vectors perpendicular to unit d.
void perpendicular_basis(const glm::vec3& d, glm::vec3* u, glm::vec3* v) {
    const glm::vec3 helper = std::fabs(d.y) < 0.9f ? glm::vec3(0, 1, 0) : glm::vec3(1, 0, 0);
    *u = glm::normalize(glm::cross(d, helper));
    *v = glm::cross(d, *u);
}

void add_ball(Geometry& g, const glm::vec3& centre, float radius, int joint) {
    constexpr int kRings = 6, kSegments = 10;
    constexpr float kPi = 3.14159265358979f;
    const uint16_t top = g.vertex(centre + glm::vec3(0, radius, 0), {0, 1, 0}, joint);
    std::vector<uint16_t> ring_start;
    for (int i = 1; i < kRings; ++i) {
        const float phi = kPi * static_cast<float>(i) / kRings;
        ring_start.push_back(static_cast<uint16_t>(g.positions.size()));
        for (int k = 0; k < kSegments; ++k) {
            const float theta = 2.0f * kPi * static_cast<float>(k) / kSegments;
            const glm::vec3 n(std::sin(phi) * std::cos(theta), std::cos(phi), std::sin(phi) * std::sin(theta));
            g.vertex(centre + radius * n, n, joint);
        }
    }
    const uint16_t bottom = g.vertex(centre - glm::vec3(0, radius, 0), {0, -1, 0}, joint);
    auto at = [&](size_t ring, int k) { return static_cast<uint16_t>(ring_start[ring] + (k % kSegments)); };
    for (int k = 0; k < kSegments; ++k) {
        g.triangle(top, at(0, k), at(0, k + 1), centre);
        for (size_t r = 0; r + 1 < ring_start.size(); ++r) {
            g.triangle(at(r, k), at(r + 1, k), at(r, k + 1), centre);
            g.triangle(at(r, k + 1), at(r + 1, k), at(r + 1, k + 1), centre);
        }
        g.triangle(bottom, at(ring_start.size() - 1, k + 1), at(ring_start.size() - 1, k), centre);
    }
}

void add_prism(Geometry& g, const glm::vec3& a, const glm::vec3& b, float radius, int joint) {
    constexpr int kSides = 8;
    constexpr float kPi = 3.14159265358979f;
    const glm::vec3 d = glm::normalize(b - a);
    glm::vec3 u, v;
    perpendicular_basis(d, &u, &v);
    const glm::vec3 mid = 0.5f * (a + b);
    const uint16_t first = static_cast<uint16_t>(g.positions.size());
    for (int k = 0; k < kSides; ++k) {
        const float theta = 2.0f * kPi * static_cast<float>(k) / kSides;
        const glm::vec3 n = std::cos(theta) * u + std::sin(theta) * v;
        g.vertex(a + radius * n, n, joint);
        g.vertex(b + radius * n, n, joint);
    }
    for (int k = 0; k < kSides; ++k) {
        const uint16_t a0 = first + 2 * k, b0 = a0 + 1;
        const uint16_t a1 = first + 2 * ((k + 1) % kSides), b1 = a1 + 1;
        // The inside point is on the axis next to the quad, so the winding test is exact.
        g.triangle(a0, b0, a1, mid);
        g.triangle(a1, b0, b1, mid);
    }
}

tinygltf::Value text_value(const std::string& s) { return tinygltf::Value(s); }

std::vector<float> flatten(const std::vector<glm::vec3>& v) {
    std::vector<float> out;
    out.reserve(v.size() * 3);
    for (const glm::vec3& p : v) out.insert(out.end(), {p.x, p.y, p.z});
    return out;
}

std::string percent_encode(const std::string& s) {
    std::string out;
    for (unsigned char c : s) {
        if (std::isalnum(c) || c == '-' || c == '_' || c == '.' || c == '~') {
            out += static_cast<char>(c);
        } else {
            char buf[4];
            std::snprintf(buf, sizeof buf, "%%%02X", c);
            out += buf;
        }
    }
    return out;
}

void add_skeleton_and_body(tinygltf::Model& model, BufferWriter& writer, const RestSkeleton& rest) {
    // Joint nodes 0..20 in MMM order.
    for (int j = 0; j < kNumJoints; ++j) {
        tinygltf::Node n;
        n.name = joint_display_name(j);
        n.translation = {rest.offsets[j].x, rest.offsets[j].y, rest.offsets[j].z};
        for (int c = 0; c < kNumJoints; ++c)
            if (joint_parent(c) == j) n.children.push_back(c);
        tinygltf::Value::Object extras;
        extras["mmm_code"] = text_value(joint_code(j));
        extras["mmm_index"] = tinygltf::Value(j);
        n.extras = tinygltf::Value(extras);
        model.nodes.push_back(n);
    }
    tinygltf::Node armature;
    armature.name = "Armature";
    armature.children = {kRoot};
    tinygltf::Value::Object arm_extras;
    arm_extras["skeleton"] = text_value("MMM 21 joints (KIT Motion-Language), as used by TEMOS");
    arm_extras["rest_pose"] = text_value("canonical T-pose, bone lengths = median over frames");
    arm_extras["units"] = text_value("metres, Y up, facing +Z at the first frame, floor at y = 0");
    armature.extras = tinygltf::Value(arm_extras);
    model.nodes.push_back(armature);
    const int armature_index = static_cast<int>(model.nodes.size() - 1);

    // Skin: inverse bind matrices of the rest pose (pure translations, rotations are identity).
    std::vector<float> ibm;
    for (int j = 0; j < kNumJoints; ++j) {
        const glm::vec3 w = rest.world[j];
        const float m[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, -w.x, -w.y, -w.z, 1};
        ibm.insert(ibm.end(), m, m + 16);
    }
    tinygltf::Skin skin;
    skin.name = "Armature";
    skin.inverseBindMatrices = writer.floats(ibm, 16, -1, false, "inverse bind matrices");
    skin.skeleton = kRoot;
    for (int j = 0; j < kNumJoints; ++j) skin.joints.push_back(j);
    model.skins.push_back(skin);

    // Materials, one per chain.
    for (int c = 0; c < kNumChains; ++c) {
        tinygltf::Material mat;
        mat.name = kChainMaterialNames[c];
        mat.pbrMetallicRoughness.baseColorFactor = {srgb_to_linear(kChainSrgb[c][0]), srgb_to_linear(kChainSrgb[c][1]),
                                                    srgb_to_linear(kChainSrgb[c][2]), 1.0};
        mat.pbrMetallicRoughness.metallicFactor = 0.0;
        mat.pbrMetallicRoughness.roughnessFactor = 0.7;
        model.materials.push_back(mat);
    }

    // Stick figure in the rest pose: a ball per joint (bound to it), a prism per bone (bound to
    // the bone's parent joint, whose rotation moves it), coloured by chain.
    Geometry chains[kNumChains];
    for (int j = 0; j < kNumJoints; ++j) {
        if (j == kBUN)
            add_ball(chains[joint_chain(j)], display_head_centre(rest.world[kBLN], rest.world[kBUN]), kDisplayHeadRadius, j);
        else
            add_ball(chains[joint_chain(j)], rest.world[j], kJointRadius, j);
        const int p = joint_parent(j);
        if (p >= 0) add_prism(chains[joint_chain(j)], rest.world[p], rest.world[j], kBoneRadius, p);
    }
    tinygltf::Mesh mesh;
    mesh.name = "Body";
    for (int c = 0; c < kNumChains; ++c) {
        const Geometry& g = chains[c];
        tinygltf::Primitive prim;
        prim.mode = TINYGLTF_MODE_TRIANGLES;
        prim.material = c;
        prim.attributes["POSITION"] = writer.floats(flatten(g.positions), 3, kArrayBuffer, true);
        prim.attributes["NORMAL"] = writer.floats(flatten(g.normals), 3, kArrayBuffer, false);
        prim.attributes["JOINTS_0"] = writer.ubyte4(g.joints);
        std::vector<float> weights;
        for (size_t i = 0; i < g.positions.size(); ++i) weights.insert(weights.end(), {1.0f, 0.0f, 0.0f, 0.0f});
        prim.attributes["WEIGHTS_0"] = writer.floats(weights, 4, kArrayBuffer, false);
        prim.indices = writer.indices(g.indices);
        mesh.primitives.push_back(prim);
    }
    model.meshes.push_back(mesh);
    tinygltf::Node body;
    body.name = "Body";
    body.mesh = 0;
    body.skin = 0;
    model.nodes.push_back(body);
    const int body_index = static_cast<int>(model.nodes.size() - 1);

    tinygltf::Scene scene;
    scene.name = "Scene";
    scene.nodes = {armature_index, body_index};
    model.scenes.push_back(scene);
    model.defaultScene = 0;
}

void add_animation(tinygltf::Model& model, BufferWriter& writer, const Motion& source, const SolvedMotion& solved, int index) {
    tinygltf::Animation anim;
    anim.name = "sample_" + std::to_string(index);
    std::vector<float> times(static_cast<size_t>(solved.frames));
    for (int k = 0; k < solved.frames; ++k) times[static_cast<size_t>(k)] = static_cast<float>(k / static_cast<double>(solved.fps));
    const int input = writer.floats(times, 1, -1, true, anim.name + " times");

    auto add_channel = [&](int node, const char* path, int output) {
        tinygltf::AnimationSampler s;
        s.input = input;
        s.output = output;
        s.interpolation = "LINEAR";
        anim.samplers.push_back(s);
        tinygltf::AnimationChannel ch;
        ch.sampler = static_cast<int>(anim.samplers.size() - 1);
        ch.target_node = node;
        ch.target_path = path;
        anim.channels.push_back(ch);
    };
    add_channel(kRoot, "translation", writer.floats(flatten(solved.root_translation), 3, -1, false));
    for (int j = 0; j < kNumJoints; ++j) {
        if (joint_is_leaf(j)) continue;
        std::vector<float> q;
        q.reserve(static_cast<size_t>(solved.frames) * 4);
        for (int t = 0; t < solved.frames; ++t) {
            const glm::quat& r = solved.rotation(t, j);
            q.insert(q.end(), {r.x, r.y, r.z, r.w});  // glTF order: x, y, z, w
        }
        add_channel(j, "rotation", writer.floats(q, 4, -1, false));
    }
    if (solved.exact()) {
        for (int j = 1; j < kNumJoints; ++j) {
            std::vector<glm::vec3> tr(static_cast<size_t>(solved.frames));
            for (int t = 0; t < solved.frames; ++t) tr[static_cast<size_t>(t)] = solved.translations[static_cast<size_t>(t) * kNumJoints + j];
            add_channel(j, "translation", writer.floats(flatten(tr), 3, -1, false));
        }
    }
    tinygltf::Value::Object extras;
    extras["index"] = tinygltf::Value(index);
    extras["text"] = text_value(source.provenance.text);
    // An integer in the JSON when it fits tinygltf's int (seeds usually do), else a number.
    const long long seed = source.provenance.seed;
    extras["seed"] = seed >= INT32_MIN && seed <= INT32_MAX ? tinygltf::Value(static_cast<int>(seed)) : tinygltf::Value(static_cast<double>(seed));
    extras["fact"] = tinygltf::Value(static_cast<double>(source.provenance.fact));
    extras["fps"] = tinygltf::Value(static_cast<double>(solved.fps));
    extras["source_fps"] = tinygltf::Value(static_cast<double>(source.fps));
    extras["frames"] = tinygltf::Value(solved.frames);
    extras["source"] = text_value(source.provenance.source);
    extras["label"] = text_value(source.label);
    extras["exact"] = tinygltf::Value(solved.exact());
    extras["feet_cleaned"] = tinygltf::Value(source.provenance.feet_cleaned);
    anim.extras = tinygltf::Value(extras);
    model.animations.push_back(anim);
}

}  // namespace

tinygltf::Model build_gltf_model(const std::vector<Motion>& motions, const GltfExportOptions& options, GltfExportReport* report) {
    const std::vector<Motion> prepared = prepare_motions_for_export(motions, options.fps_out);
    std::vector<const Motion*> ptrs;
    for (const Motion& m : prepared) ptrs.push_back(&m);
    const RestSkeleton rest = build_rest_skeleton(ptrs);

    tinygltf::Model model;
    model.asset.version = "2.0";
    model.asset.generator = "temos-viz";
    BufferWriter writer(model);
    add_skeleton_and_body(model, writer, rest);

    GltfExportReport local;
    GltfExportReport& r = report ? *report : local;
    r = GltfExportReport{};
    r.rest = rest;
    double total = 0.0;
    size_t count = 0;
    for (size_t i = 0; i < prepared.size(); ++i) {
        const SolvedMotion solved = solve_rotations(prepared[i], rest, SolveOptions{options.exact});
        add_animation(model, writer, motions[i], solved, static_cast<int>(i));
        const FkError e = compare_positions(prepared[i].joints, forward_kinematics(rest, solved));
        r.per_motion.push_back(e);
        r.frames.push_back(solved.frames);
        r.fps.push_back(solved.fps);
        total += e.mean * static_cast<double>(prepared[i].joints.size());
        count += prepared[i].joints.size();
        r.fk_error.max = std::max(r.fk_error.max, e.max);
        for (int j = 0; j < kNumJoints; ++j) r.fk_error.joint_max[j] = std::max(r.fk_error.joint_max[j], e.joint_max[j]);
    }
    r.fk_error.mean = count ? total / static_cast<double>(count) : 0.0;
    r.animations = static_cast<int>(prepared.size());
    // The buffer's length is a multiple of 4, as GLB chunks must be.
    while (model.buffers[0].data.size() % 4 != 0) model.buffers[0].data.push_back(0);
    return model;
}

std::string serialise_glb(const tinygltf::Model& model) {
    tinygltf::TinyGLTF gltf;
    std::ostringstream out;
    if (!gltf.WriteGltfSceneToStream(&model, out, false, true)) throw std::runtime_error("tinygltf: GLB serialisation failed");
    return out.str();
}

std::string serialise_gltf_json(const tinygltf::Model& model, const std::string& bin_uri, std::string* bin) {
    // tinygltf embeds buffers of a stream as base64 data URIs; serialise without the bytes and
    // point the buffer at the external file instead.
    tinygltf::Model light = model;
    const size_t byte_length = model.buffers.empty() ? 0 : model.buffers[0].data.size();
    if (!light.buffers.empty()) light.buffers[0].data.clear();
    tinygltf::TinyGLTF gltf;
    std::ostringstream out;
    if (!gltf.WriteGltfSceneToStream(&light, out, true, false)) throw std::runtime_error("tinygltf: glTF serialisation failed");
    nlohmann::json doc = nlohmann::json::parse(out.str());
    if (byte_length > 0) {
        doc["buffers"][0]["byteLength"] = byte_length;
        doc["buffers"][0]["uri"] = bin_uri;
    }
    if (bin) bin->assign(model.buffers.empty() ? std::string() : std::string(model.buffers[0].data.begin(), model.buffers[0].data.end()));
    return doc.dump(2) + "\n";
}

std::string gltf_bin_path(const std::string& gltf_path) {
    std::filesystem::path p(gltf_path);
    p.replace_extension(".bin");
    return p.string();
}

GltfExportReport export_gltf(const std::string& path, const std::vector<Motion>& motions, const GltfExportOptions& options) {
    const std::string ext = file_extension(path);
    if (ext != ".glb" && ext != ".gltf") throw_input_error(path, 0, "unknown glTF extension '" + ext + "' (use .glb or .gltf)");
    check_output_path(path);
    if (ext == ".gltf") check_output_path(gltf_bin_path(path));
    GltfExportReport report;
    const tinygltf::Model model = build_gltf_model(motions, options, &report);
    if (ext == ".glb") {
        write_file_atomically(path, serialise_glb(model));
        report.files = {path};
    } else {
        const std::string bin_path = gltf_bin_path(path);
        std::string bin;
        const std::string json = serialise_gltf_json(model, percent_encode(std::filesystem::path(bin_path).filename().string()), &bin);
        // Both or neither: a .gltf never lands beside an old or missing buffer. The .bin is renamed
        // first, so a .gltf only ever appears next to a complete buffer.
        OutputTransaction both;
        write_file_atomically(bin_path, bin);
        write_file_atomically(path, json);
        both.commit();
        report.files = {path, bin_path};
    }
    return report;
}

}  // namespace tv
