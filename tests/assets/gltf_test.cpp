#include "clearway/assets/gltf.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <random>

#include "status_check.hpp"

using namespace cw::assets;
using nlohmann::json;
namespace fs = std::filesystem;
using cw::test::succeeded;

namespace {

const std::string kToyCar = std::string(CW_SHARED_DATA) + "/gltf/ToyCar/glTF/ToyCar.gltf";

fs::path out_dir(const std::string& name) {
  const fs::path d = fs::path(CW_TEST_OUT_DIR) / "gltf" / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

void write_file(const fs::path& p, const std::string& bytes) {
  std::ofstream f(p, std::ios::binary);
  f.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

template <class T>
void put(std::string& bin, const T& v) {
  bin.append(reinterpret_cast<const char*>(&v), sizeof v);
}

// A unit quad in the xy plane (two triangles, counter-clockwise towards +z), UVs, optional normals,
// u16 indices, and a node tree Body → {WheelL, WheelR}. Returns the JSON and fills `bin`.
json make_quad(std::string& bin, bool with_normals, const std::string& bin_uri = "quad.bin") {
  bin.clear();
  const float pos[4][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  for (auto& p : pos) {
    for (float c : p) put(bin, c);
  }
  const std::size_t nrm_off = bin.size();
  if (with_normals) {
    for (int i = 0; i < 4; ++i) {
      for (float c : {0.0f, 0.0f, 1.0f}) put(bin, c);
    }
  }
  const std::size_t uv_off = bin.size();
  const float uv[4][2] = {{0, 1}, {1, 1}, {1, 0}, {0, 0}};
  for (auto& t : uv) {
    for (float c : t) put(bin, c);
  }
  const std::size_t idx_off = bin.size();
  for (std::uint16_t i : {0, 1, 2, 0, 2, 3}) put(bin, i);
  while (bin.size() % 4) bin.push_back('\0');

  json j;
  j["asset"] = {{"version", "2.0"}};
  j["buffers"] = json::array({{{"uri", bin_uri}, {"byteLength", bin.size()}}});
  j["bufferViews"] = json::array();
  j["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", 0}, {"byteLength", 48}});
  if (with_normals) j["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", nrm_off}, {"byteLength", 48}});
  j["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", uv_off}, {"byteLength", 32}});
  j["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", idx_off}, {"byteLength", 12}});
  const int vnrm = with_normals ? 1 : -1;
  const int vuv = with_normals ? 2 : 1;
  const int vidx = vuv + 1;
  j["accessors"] = json::array();
  j["accessors"].push_back({{"bufferView", 0},
                            {"componentType", 5126},
                            {"count", 4},
                            {"type", "VEC3"},
                            {"min", {0, 0, 0}},
                            {"max", {1, 1, 0}}});
  j["accessors"].push_back({{"bufferView", vuv}, {"componentType", 5126}, {"count", 4}, {"type", "VEC2"}});
  j["accessors"].push_back({{"bufferView", vidx}, {"componentType", 5123}, {"count", 6}, {"type", "SCALAR"}});
  json attributes = {{"POSITION", 0}, {"TEXCOORD_0", 1}};
  if (with_normals) {
    j["accessors"].push_back({{"bufferView", vnrm}, {"componentType", 5126}, {"count", 4}, {"type", "VEC3"}});
    attributes["NORMAL"] = 3;
  }
  j["meshes"] = json::array(
      {{{"name", "Quad"},
        {"primitives", json::array({{{"attributes", attributes}, {"indices", 2}, {"material", 0}}})}}});
  j["materials"] = json::array(
      {{{"name", "Paint"}, {"pbrMetallicRoughness", {{"baseColorFactor", {0.8, 0.1, 0.1, 1.0}}}}}});
  j["nodes"] =
      json::array({{{"name", "Body"}, {"mesh", 0}, {"children", {1, 2}}, {"translation", {0, 0.5, 0}}},
                   {{"name", "WheelL"}, {"mesh", 0}, {"translation", {-1, 0, 0}}, {"scale", {0.5, 0.5, 0.5}}},
                   {{"name", "WheelR"}, {"mesh", 0}, {"translation", {1, 0, 0}}}});
  j["scenes"] = json::array({{{"nodes", {0}}}});
  j["scene"] = 0;
  return j;
}

fs::path write_quad(const std::string& name, bool with_normals = true, json* edit_json = nullptr,
                    std::string* edit_bin = nullptr) {
  const fs::path d = out_dir(name);
  std::string bin;
  json j = make_quad(bin, with_normals);
  if (edit_json) {
    j = *edit_json;
  }
  if (edit_bin) bin = *edit_bin;
  write_file(d / "quad.gltf", j.dump(1));
  write_file(d / "quad.bin", bin);
  return d / "quad.gltf";
}

// A GLB container (glTF 2.0 §4.4): 12-byte header, a JSON chunk padded with spaces, a BIN chunk.
std::string make_glb(json j, const std::string& bin) {
  j["buffers"][0].erase("uri");
  std::string js = j.dump();
  while (js.size() % 4) js.push_back(' ');
  std::string b = bin;
  while (b.size() % 4) b.push_back('\0');
  std::string out;
  const std::uint32_t total = static_cast<std::uint32_t>(12 + 8 + js.size() + 8 + b.size());
  put(out, std::uint32_t{0x46546C67});  // "glTF"
  put(out, std::uint32_t{2});
  put(out, total);
  put(out, static_cast<std::uint32_t>(js.size()));
  put(out, std::uint32_t{0x4E4F534A});  // "JSON"
  out += js;
  put(out, static_cast<std::uint32_t>(b.size()));
  put(out, std::uint32_t{0x004E4942});  // "BIN\0"
  out += b;
  return out;
}

// The message of a load that must fail with `code`.
std::string load_error(const fs::path& p, cw::Errc code = cw::Errc::bad_format) {
  Model m;
  const cw::Status st = load_gltf(p.string(), GltfOptions{}, m);
  EXPECT_FALSE(st) << p;
  EXPECT_EQ(st.code(), code) << p << ": " << st.message();
  EXPECT_TRUE(m.meshes.empty());
  return st.message();
}

}  // namespace

TEST(Gltf, toycar_loads_meshes_materials_textures_and_nodes) {
  if (!fs::exists(kToyCar))
    GTEST_SKIP() << kToyCar << " is absent (../shared/data is not beside the repository)";
  Model m;
  ASSERT_TRUE(succeeded(load_gltf(kToyCar, GltfOptions{}, m)));
  ASSERT_EQ(m.meshes.size(), 3u);
  EXPECT_EQ(m.nodes.size(), 11u);
  EXPECT_EQ(m.roots.size(), 11u);
  EXPECT_GE(m.find_node("ToyCar"), 0);
  EXPECT_GE(m.find_node("Fabric"), 0);
  EXPECT_GE(m.find_node("Glass"), 0);
  EXPECT_EQ(m.find_node("Wheel"), -1);
  // The body mesh: accessor counts from the file (266,511 indices, 66,951 vertices).
  const ModelMesh& body = m.meshes[0];
  ASSERT_EQ(body.primitives.size(), 1u);
  EXPECT_EQ(body.primitives[0].mesh.indices.size(), 266'511u - 266'511u % 3);
  EXPECT_EQ(body.primitives[0].mesh.vertices.size(), 66'951u);
  // Base-colour textures are decoded to RGBA.
  ASSERT_EQ(m.materials.size(), 3u);
  const int img = m.materials[0].base_colour_image;
  ASSERT_GE(img, 0);
  const ModelImage& tex = m.images[static_cast<std::size_t>(img)];
  EXPECT_GT(tex.width, 0);
  EXPECT_EQ(tex.rgba.size(), static_cast<std::size_t>(tex.width) * tex.height * 4);
}

TEST(Gltf, toycar_node_bounds_follow_rotation_and_scale) {
  if (!fs::exists(kToyCar)) GTEST_SKIP() << kToyCar << " is absent";
  Model m;
  ASSERT_TRUE(succeeded(load_gltf(kToyCar, GltfOptions{}, m)));
  const ModelNode& n = m.nodes[static_cast<std::size_t>(m.find_node("ToyCar"))];
  // Accessor 1 bounds: min (-93.53764, -194.049515, -126.166245), max (93.5376358, 189.744751, -9.92424).
  // The node rotates +90° about x (q = (0.7071068, 0, 0, 0.7071067)), mapping (x, y, z) to (x, −z, y),
  // and scales by 1e-4.
  const double s = 1e-4;
  EXPECT_NEAR(n.bounds.min.x, -93.53764 * s, 1e-6);
  EXPECT_NEAR(n.bounds.max.x, 93.5376358 * s, 1e-6);
  EXPECT_NEAR(n.bounds.min.y, 9.92424 * s, 1e-6);
  EXPECT_NEAR(n.bounds.max.y, 126.166245 * s, 1e-6);
  EXPECT_NEAR(n.bounds.min.z, -194.049515 * s, 1e-6);
  EXPECT_NEAR(n.bounds.max.z, 189.744751 * s, 1e-6);
  // The mesh's own bounds are the accessor's.
  EXPECT_NEAR(m.meshes[0].bounds.min.y, -194.049515, 1e-3);
}

TEST(Gltf, node_hierarchy_keeps_wheels_separate_with_composed_transforms) {
  Model m;
  ASSERT_TRUE(succeeded(load_gltf(write_quad("tree").string(), GltfOptions{}, m)));
  const int body = m.find_node("Body"), wl = m.find_node("WheelL"), wr = m.find_node("WheelR");
  ASSERT_GE(body, 0);
  ASSERT_GE(wl, 0);
  EXPECT_EQ(m.nodes[static_cast<std::size_t>(wl)].parent, body);
  EXPECT_EQ(m.nodes[static_cast<std::size_t>(wr)].parent, body);
  EXPECT_EQ(m.roots, std::vector<int>{body});
  // WheelL world = translate(0, 0.5, 0) · translate(−1, 0, 0) · scale(0.5): the quad spans x ∈ [−1, −0.5].
  const cw::math::Aabb& b = m.nodes[static_cast<std::size_t>(wl)].bounds;
  EXPECT_FLOAT_EQ(b.min.x, -1.0f);
  EXPECT_FLOAT_EQ(b.max.x, -0.5f);
  EXPECT_FLOAT_EQ(b.min.y, 0.5f);
  EXPECT_FLOAT_EQ(b.max.y, 1.0f);
  // The body's bounds hold both wheels: x from −1 (WheelL) to 2 (WheelR at +1, unit quad).
  EXPECT_FLOAT_EQ(m.nodes[static_cast<std::size_t>(body)].bounds.min.x, -1.0f);
  EXPECT_FLOAT_EQ(m.nodes[static_cast<std::size_t>(body)].bounds.max.x, 2.0f);
  EXPECT_EQ(m.triangles(), 6u);
  EXPECT_FLOAT_EQ(m.materials[0].base_colour.r, 0.8f);
}

TEST(Gltf, missing_normals_are_generated_facing_the_winding) {
  Model m;
  ASSERT_TRUE(succeeded(load_gltf(write_quad("no_normals", false).string(), GltfOptions{}, m)));
  for (const cw::gfx::Vertex& v : m.meshes[0].primitives[0].mesh.vertices) {
    EXPECT_FLOAT_EQ(v.normal[0], 0.0f);
    EXPECT_FLOAT_EQ(v.normal[1], 0.0f);
    EXPECT_FLOAT_EQ(v.normal[2], 1.0f);  // counter-clockwise seen from +z
  }
}

TEST(Gltf, scale_and_z_up_are_applied_above_the_roots) {
  const std::string path = write_quad("axes").string();
  Model m;
  GltfOptions o;
  o.scale = 2.0f;
  ASSERT_TRUE(succeeded(load_gltf(path, o, m)));
  // Unscaled, the model spans x ∈ [−1, 2] and y ∈ [0.5, 1.5] (Body is lifted by 0.5).
  EXPECT_FLOAT_EQ(m.bounds.max.x, 4.0f);
  EXPECT_FLOAT_EQ(m.bounds.max.y, 3.0f);
  o.scale = 1.0f;
  o.up = UpAxis::z;
  ASSERT_TRUE(succeeded(load_gltf(path, o, m)));
  // z-up source: its +y becomes −z, and its +z (depth 0 here) becomes +y.
  EXPECT_NEAR(m.bounds.min.z, -1.5f, 1e-6f);
  EXPECT_NEAR(m.bounds.max.z, -0.5f, 1e-6f);
  EXPECT_NEAR(m.bounds.max.y, 0.0f, 1e-6f);
  EXPECT_NEAR(m.bounds.min.y, 0.0f, 1e-6f);
}

TEST(Gltf, glb_loads_like_the_gltf_it_packs) {
  std::string bin;
  const json j = make_quad(bin, true);
  const fs::path d = out_dir("glb");
  write_file(d / "quad.glb", make_glb(j, bin));
  Model m;
  ASSERT_TRUE(succeeded(load_gltf((d / "quad.glb").string(), GltfOptions{}, m)));
  EXPECT_EQ(m.triangles(), 6u);
  EXPECT_EQ(m.nodes.size(), 3u);
}

TEST(Gltf, triangle_strips_become_lists) {
  std::string bin;
  json j = make_quad(bin, true);
  // Indices 0 1 3 2 as a strip: triangles (0,1,3) and (3,1,2)... both counter-clockwise towards +z.
  std::string b = bin;
  const std::size_t idx_off = j["bufferViews"][3]["byteOffset"];
  const std::uint16_t strip[4] = {0, 1, 3, 2};
  std::memcpy(&b[idx_off], strip, sizeof strip);
  j["accessors"][2]["count"] = 4;
  j["meshes"][0]["primitives"][0]["mode"] = 5;
  Model m;
  ASSERT_TRUE(succeeded(load_gltf(write_quad("strip", true, &j, &b).string(), GltfOptions{}, m)));
  const MeshData& mesh = m.meshes[0].primitives[0].mesh;
  ASSERT_EQ(mesh.indices, (std::vector<std::uint32_t>{0, 1, 3, 3, 1, 2}));
}

TEST(Gltf, missing_file_is_an_error_naming_it) {
  const std::string e = load_error("/nonexistent/car.gltf", cw::Errc::bad_file);
  EXPECT_NE(e.find("/nonexistent/car.gltf: no such file"), std::string::npos) << e;
}

TEST(Gltf, truncated_bin_is_an_error) {
  std::string bin;
  json j = make_quad(bin, true);
  std::string cut = bin.substr(0, bin.size() / 2);
  const std::string e = load_error(write_quad("truncated", true, &j, &cut));
  EXPECT_NE(e.find("quad.gltf"), std::string::npos) << e;
  EXPECT_FALSE(e.empty());
}

TEST(Gltf, out_of_range_accessor_is_an_error) {
  std::string bin;
  json j = make_quad(bin, true);
  j["accessors"][0]["count"] = 400;  // 400 VEC3 floats do not fit the 48-byte view
  const std::string e = load_error(write_quad("accessor_range", true, &j));
  EXPECT_NE(e.find("reads past the end"), std::string::npos) << e;
  EXPECT_NE(e.find("mesh 0 'Quad' primitive 0"), std::string::npos) << e;
}

// 12-byte VEC3 floats: 12 * 2^62 is 3 * 2^64, which wraps to 0 in 64 bits, so a check that multiplies
// before it compares would pass this count and the loader would then try to allocate 2^62 vertices.
TEST(Gltf, accessor_count_whose_byte_size_wraps_64_bits_is_an_error) {
  for (std::uint64_t count : {(std::uint64_t{1} << 62) + 1, std::numeric_limits<std::uint64_t>::max(),
                              (std::uint64_t{1} << 63) / 3 + 1}) {
    std::string bin;
    json j = make_quad(bin, true);
    j["accessors"][0]["count"] = count;
    const std::string e = load_error(write_quad("accessor_wrap", true, &j));
    EXPECT_NE(e.find("quad.gltf"), std::string::npos) << e;
    EXPECT_NE(e.find("reads past the end of buffer view"), std::string::npos) << count << ": " << e;
  }
}

// A view that claims to start past its buffer: offset + length would wrap if added.
TEST(Gltf, buffer_view_beyond_its_buffer_is_an_error) {
  std::string bin;
  json j = make_quad(bin, true);
  j["bufferViews"][0]["byteOffset"] = std::numeric_limits<std::uint64_t>::max() - 8;
  const std::string e = load_error(write_quad("view_wrap", true, &j));
  EXPECT_NE(e.find("quad.gltf"), std::string::npos) << e;
  EXPECT_FALSE(e.empty());
}

TEST(Gltf, index_beyond_the_vertices_is_an_error) {
  std::string bin;
  json j = make_quad(bin, true);
  std::string b = bin;
  const std::size_t idx_off = j["bufferViews"][3]["byteOffset"];
  const std::uint16_t bad = 9;
  std::memcpy(&b[idx_off + 2], &bad, 2);
  const std::string e = load_error(write_quad("index_range", true, &j, &b));
  EXPECT_NE(e.find("beyond the 4 vertices"), std::string::npos) << e;
}

TEST(Gltf, line_primitives_are_an_error) {
  std::string bin;
  json j = make_quad(bin, true);
  j["meshes"][0]["primitives"][0]["mode"] = 1;
  const std::string e = load_error(write_quad("lines", true, &j));
  EXPECT_NE(e.find("mode 1 (LINES) is not supported"), std::string::npos) << e;
}

TEST(Gltf, nan_position_is_an_error) {
  std::string bin;
  json j = make_quad(bin, true);
  std::string b = bin;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::memcpy(&b[4 * 4], &nan, 4);  // vertex 1, x
  const std::string e = load_error(write_quad("nan", true, &j, &b));
  EXPECT_NE(e.find("POSITION of vertex 1 is not a finite number"), std::string::npos) << e;
}

TEST(Gltf, malformed_json_is_an_error) {
  const fs::path d = out_dir("malformed");
  write_file(d / "bad.gltf", "{ \"asset\": { \"version\": \"2.0\" }, \"meshes\": [ { ");
  const std::string e = load_error(d / "bad.gltf");
  EXPECT_NE(e.find("bad.gltf"), std::string::npos) << e;
}

TEST(Gltf, missing_material_and_child_indices_are_errors) {
  std::string bin;
  json j = make_quad(bin, true);
  j["meshes"][0]["primitives"][0]["material"] = 7;
  EXPECT_FALSE(load_error(write_quad("material", true, &j)).empty());
  j = make_quad(bin, true);
  j["nodes"][0]["children"] = {1, 9};
  EXPECT_FALSE(load_error(write_quad("child", true, &j)).empty());
}

// 240 mutated copies of the quad: byte flips, truncations and number changes in the JSON and in the
// .bin. Every load must end in success or a clean error (the sanitizer build checks memory safety).
TEST(Gltf, mutated_files_load_or_fail_cleanly) {
  std::string bin;
  const json base = make_quad(bin, true);
  const std::string text = base.dump(1);
  const fs::path d = out_dir("fuzz");
  std::mt19937 rng(2024);
  int loaded = 0, failed = 0;
  for (int i = 0; i < 240; ++i) {
    std::string t = text, b = bin;
    const int kind = i % 6;
    if (kind == 0) {  // flip random bytes of the JSON
      for (int k = 0; k < 1 + static_cast<int>(rng() % 4); ++k)
        t[rng() % t.size()] = static_cast<char>(rng() % 256);
    } else if (kind == 1) {  // truncate the JSON
      t.resize(rng() % t.size());
    } else if (kind == 2) {  // change a digit in the JSON (counts, offsets, indices)
      for (int tries = 0; tries < 64; ++tries) {
        const std::size_t at = rng() % t.size();
        if (t[at] >= '0' && t[at] <= '9') {
          t[at] = static_cast<char>('0' + rng() % 10);
          break;
        }
      }
    } else if (kind == 3) {  // flip random bytes of the .bin
      for (int k = 0; k < 1 + static_cast<int>(rng() % 8); ++k)
        b[rng() % b.size()] = static_cast<char>(rng() % 256);
    } else if (kind == 4) {  // truncate the .bin
      b.resize(rng() % b.size());
    } else {  // insert a large number somewhere numeric
      const std::size_t at = t.find("\"count\"");
      if (at != std::string::npos) t.insert(at + 8, std::to_string(rng()));
    }
    write_file(d / "m.gltf", t);
    write_file(d / "quad.bin", b);  // the buffer's uri, unless the mutation changed it
    Model m;
    const cw::Status st = load_gltf((d / "m.gltf").string(), GltfOptions{}, m);
    const std::string& error = st.message();
    if (st) {
      ++loaded;
      for (const ModelMesh& mesh : m.meshes) {
        for (const ModelPrimitive& p : mesh.primitives) {
          for (std::uint32_t idx : p.mesh.indices) ASSERT_LT(idx, p.mesh.vertices.size()) << "mutation " << i;
        }
      }
    } else {
      ++failed;
      EXPECT_NE(error.find("m.gltf"), std::string::npos) << "mutation " << i << ": " << error;
    }
  }
  EXPECT_GT(failed, 0);
  EXPECT_EQ(loaded + failed, 240);
}
