// safetensors.cpp: validated reader (memory-mapped) and writer of .safetensors files.
#include "model/safetensors.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <set>
#include <stdexcept>

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include "motion/error.h"
#include "motion/file_io.h"

namespace tv {

// [SECTION] dtypes and conversions

namespace {
struct DTypeRow {
    DType dtype;
    const char* name;
    std::size_t size;
    bool is_float;
};
constexpr DTypeRow kDTypes[] = {
    {DType::kBool, "BOOL", 1, false}, {DType::kU8, "U8", 1, false},
    {DType::kI8, "I8", 1, false},     {DType::kI16, "I16", 2, false},
    {DType::kI32, "I32", 4, false},   {DType::kI64, "I64", 8, false},
    {DType::kF16, "F16", 2, true},    {DType::kBF16, "BF16", 2, true},
    {DType::kF32, "F32", 4, true},    {DType::kF64, "F64", 8, true},
};
const DTypeRow& row(DType d) {
    for (const DTypeRow& r : kDTypes)
        if (r.dtype == d) return r;
    throw std::logic_error("unknown DType");
}

std::uint32_t float_bits(float f) {
    std::uint32_t u;
    std::memcpy(&u, &f, 4);
    return u;
}
float bits_float(std::uint32_t u) {
    float f;
    std::memcpy(&f, &u, 4);
    return f;
}
}  // namespace

const char* dtype_name(DType dtype) { return row(dtype).name; }
std::size_t dtype_size(DType dtype) { return row(dtype).size; }
bool dtype_is_float(DType dtype) { return row(dtype).is_float; }
std::optional<DType> dtype_from_name(const std::string& name) {
    for (const DTypeRow& r : kDTypes)
        if (name == r.name) return r.dtype;
    return std::nullopt;
}

float float_from_f16(std::uint16_t h) {
    const std::uint32_t sign = static_cast<std::uint32_t>(h & 0x8000) << 16;
    const std::uint32_t exp = (h >> 10) & 0x1F;
    const std::uint32_t mant = h & 0x3FF;
    if (exp == 0) { // zero or subnormal: mant * 2^-24
        const float v = std::ldexp(static_cast<float>(mant), -24);
        return sign ? -v : v;
    }
    if (exp == 31) return bits_float(sign | 0x7F800000 | (mant << 13));
    return bits_float(sign | ((exp - 15 + 127) << 23) | (mant << 13));
}

float float_from_bf16(std::uint16_t bits) { return bits_float(static_cast<std::uint32_t>(bits) << 16); }

std::uint16_t bf16_from_float(float value) {
    const std::uint32_t x = float_bits(value);
    if ((x & 0x7FFFFFFF) > 0x7F800000) return static_cast<std::uint16_t>((x >> 16) | 0x0040); // quiet NaN
    const std::uint32_t rounded = x + 0x7FFF + ((x >> 16) & 1); // round to nearest, ties to even
    return static_cast<std::uint16_t>(rounded >> 16);
}

std::uint16_t f16_from_float(float value) {
    const std::uint32_t x = float_bits(value);
    const std::uint16_t sign = static_cast<std::uint16_t>((x >> 16) & 0x8000);
    const std::uint32_t a = x & 0x7FFFFFFF;
    if (a >= 0x7F800000) return sign | (a > 0x7F800000 ? 0x7E00 : 0x7C00);
    if (a >= 0x477FF000) return sign | 0x7C00; // >= 65520 rounds to infinity
    if (a < 0x38800000) { // below 2^-14: a subnormal half, round(|v| * 2^24) with ties to even
        const float scaled = std::ldexp(bits_float(a), 24);
        return sign | static_cast<std::uint16_t>(std::nearbyint(scaled));
    }
    std::uint32_t h = (((a >> 23) - 127 + 15) << 10) | ((a & 0x7FFFFF) >> 13);
    const std::uint32_t rest = a & 0x1FFF;
    if (rest > 0x1000 || (rest == 0x1000 && (h & 1))) ++h; // a carry into the exponent is right
    return sign | static_cast<std::uint16_t>(h);
}

std::int64_t TensorInfo::numel() const {
    std::int64_t n = 1;
    for (std::int64_t d : shape) n *= d;
    return n;
}

std::string shape_to_string(const std::vector<std::int64_t>& shape) {
    std::string s = "[";
    for (std::size_t i = 0; i < shape.size(); ++i) s += (i ? ", " : "") + std::to_string(shape[i]);
    return s + "]";
}

// [SECTION] reader

struct SafeTensors::Storage {
    std::string owned;          // parse(): the bytes themselves
    void* map = nullptr;        // load(): the mapping
    std::size_t map_size = 0;
    ~Storage() {
        if (map) munmap(map, map_size);
    }
};

namespace {
constexpr std::uint64_t kMaxHeaderBytes = 100u << 20; // as the reference implementation

std::string tensor_place(const std::string& origin, const std::string& name) {
    return origin + ": tensor '" + name + "'";
}

// A non-negative integer that fits in 53 bits (JSON numbers beyond are not exact anywhere).
bool as_size(const nlohmann::json& v, std::uint64_t* out) {
    if (v.is_number_unsigned()) {
        *out = v.get<std::uint64_t>();
    } else if (v.is_number_integer()) {
        if (v.get<std::int64_t>() < 0) return false;
        *out = static_cast<std::uint64_t>(v.get<std::int64_t>());
    } else {
        return false;
    }
    return *out <= (std::uint64_t{1} << 53);
}
}  // namespace

SafeTensors SafeTensors::load(const std::string& path, const SafeTensorsLoadOptions& options) {
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) throw_input_error(path, 0, std::string("cannot open: ") + std::strerror(errno));
    struct stat st {};
    if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
        ::close(fd);
        throw_input_error(path, 0, "not a regular file");
    }
    auto storage = std::make_shared<Storage>();
    const std::size_t size = static_cast<std::size_t>(st.st_size);
    if (size > 0) {
        void* map = ::mmap(nullptr, size, PROT_READ, MAP_PRIVATE, fd, 0);
        if (map == MAP_FAILED) {
            ::close(fd);
            throw_input_error(path, 0, std::string("cannot map: ") + std::strerror(errno));
        }
        storage->map = map;
        storage->map_size = size;
    }
    ::close(fd);
    SafeTensors st_file;
    st_file.bytes_ = static_cast<const std::uint8_t*>(storage->map);
    st_file.size_ = size;
    st_file.storage_ = std::move(storage);
    st_file.origin_ = path;
    st_file.validate(options);
    return st_file;
}

SafeTensors SafeTensors::parse(std::string bytes, const std::string& origin,
                               const SafeTensorsLoadOptions& options) {
    auto storage = std::make_shared<Storage>();
    storage->owned = std::move(bytes);
    SafeTensors st;
    st.bytes_ = reinterpret_cast<const std::uint8_t*>(storage->owned.data());
    st.size_ = storage->owned.size();
    st.storage_ = std::move(storage);
    st.origin_ = origin;
    st.validate(options);
    return st;
}

void SafeTensors::validate(const SafeTensorsLoadOptions& options) {
    const std::string& o = origin_;
    if (size_ < 8)
        throw InputError(o + ": " + std::to_string(size_) +
                         " bytes, too short for the 8-byte header length (not a safetensors file?)");
    std::uint64_t header_len = 0;
    for (int i = 7; i >= 0; --i) header_len = (header_len << 8) | bytes_[i];
    if (header_len > size_ - 8)
        throw InputError(o + ": header length " + std::to_string(header_len) +
                         " is larger than the file (" + std::to_string(size_) +
                         " bytes): truncated or not a safetensors file");
    if (header_len > kMaxHeaderBytes)
        throw InputError(o + ": header length " + std::to_string(header_len) +
                         " exceeds the 100 MB limit");
    if (header_len < 2 || bytes_[8] != '{')
        throw InputError(o + ": the header is not a JSON object (it must start with '{')");
    data_start_ = 8 + static_cast<std::size_t>(header_len);
    const std::size_t data_size = size_ - data_start_;

    // Duplicate keys: nlohmann keeps the last one silently, so track the keys of every open object.
    std::vector<std::set<std::string>> open_objects;
    std::string duplicate;
    nlohmann::json::parser_callback_t on_event = [&](int, nlohmann::json::parse_event_t event,
                                                     nlohmann::json& parsed) {
        using E = nlohmann::json::parse_event_t;
        if (event == E::object_start) open_objects.emplace_back();
        else if (event == E::object_end && !open_objects.empty()) open_objects.pop_back();
        else if (event == E::key && !open_objects.empty() && duplicate.empty() &&
                 !open_objects.back().insert(parsed.get<std::string>()).second)
            duplicate = parsed.get<std::string>();
        return true;
    };
    nlohmann::json header;
    const char* h = reinterpret_cast<const char*>(bytes_ + 8);
    try {
        header = nlohmann::json::parse(h, h + header_len, on_event);
    } catch (const nlohmann::json::exception& e) {
        throw InputError(o + ": header is not valid JSON: " + e.what());
    }
    if (!duplicate.empty())
        throw InputError(o + ": duplicate key '" + duplicate + "' in the header");
    if (!header.is_object()) throw InputError(o + ": the header is not a JSON object");

    tensors_.clear();
    index_.clear();
    metadata_.clear();
    for (auto it = header.begin(); it != header.end(); ++it) {
        const std::string& name = it.key();
        const nlohmann::json& v = it.value();
        if (name == "__metadata__") {
            if (!v.is_object()) throw InputError(o + ": '__metadata__' must be an object of strings");
            for (auto m = v.begin(); m != v.end(); ++m) {
                if (!m.value().is_string())
                    throw InputError(o + ": '__metadata__' field '" + m.key() +
                                     "' must be a string");
                metadata_[m.key()] = m.value().get<std::string>();
            }
            continue;
        }
        const std::string place = tensor_place(o, name);
        if (name.empty()) throw InputError(o + ": a tensor has an empty name");
        if (!v.is_object()) throw InputError(place + ": entry must be an object");
        for (auto f = v.begin(); f != v.end(); ++f)
            if (f.key() != "dtype" && f.key() != "shape" && f.key() != "data_offsets")
                throw InputError(place + ": unexpected field '" + f.key() + "'");
        TensorInfo t;
        t.name = name;
        auto dt = v.find("dtype");
        if (dt == v.end() || !dt->is_string()) throw InputError(place + ": missing string field 'dtype'");
        const std::optional<DType> dtype = dtype_from_name(dt->get<std::string>());
        if (!dtype)
            throw InputError(place + ": unknown dtype '" + dt->get<std::string>() +
                             "' (known: BOOL U8 I8 I16 I32 I64 F16 BF16 F32 F64)");
        t.dtype = *dtype;
        auto sh = v.find("shape");
        if (sh == v.end() || !sh->is_array()) throw InputError(place + ": missing array field 'shape'");
        std::uint64_t numel = 1;
        for (std::size_t i = 0; i < sh->size(); ++i) {
            std::uint64_t d = 0;
            if (!as_size((*sh)[i], &d))
                throw InputError(place + ": shape[" + std::to_string(i) +
                                 "] is not a non-negative integer");
            if (d != 0 && numel > (std::uint64_t{1} << 53) / d)
                throw InputError(place + ": shape " + sh->dump() + " is impossibly large");
            numel *= d;
            t.shape.push_back(static_cast<std::int64_t>(d));
        }
        auto off = v.find("data_offsets");
        if (off == v.end() || !off->is_array() || off->size() != 2)
            throw InputError(place + ": 'data_offsets' must be an array [begin, end]");
        std::uint64_t begin = 0, end = 0;
        if (!as_size((*off)[0], &begin) || !as_size((*off)[1], &end))
            throw InputError(place + ": 'data_offsets' must be non-negative integers");
        if (end < begin)
            throw InputError(place + ": data_offsets [" + std::to_string(begin) + ", " +
                             std::to_string(end) + "] end before begin");
        if (end > data_size)
            throw InputError(place + ": data_offsets end " + std::to_string(end) +
                             " lies beyond the data section (" + std::to_string(data_size) +
                             " bytes): the file is truncated or its header lies");
        const std::uint64_t expected = numel * dtype_size(t.dtype);
        if (end - begin != expected)
            throw InputError(place + ": " + std::to_string(end - begin) + " bytes of data but shape " +
                             shape_to_string(t.shape) + " of " + dtype_name(t.dtype) + " needs " +
                             std::to_string(expected));
        t.begin = static_cast<std::size_t>(begin);
        t.end = static_cast<std::size_t>(end);
        tensors_.push_back(std::move(t));
    }

    // The data section must be covered exactly: no overlaps, holes or trailing bytes.
    std::stable_sort(tensors_.begin(), tensors_.end(), [](const TensorInfo& a, const TensorInfo& b) {
        return a.begin != b.begin ? a.begin < b.begin : a.end < b.end;
    });
    std::size_t cursor = 0;
    const TensorInfo* previous = nullptr;
    for (const TensorInfo& t : tensors_) {
        if (t.begin < cursor)
            throw InputError(tensor_place(o, t.name) + ": data [" + std::to_string(t.begin) + ", " +
                             std::to_string(t.end) + ") overlaps tensor '" + previous->name +
                             "' [" + std::to_string(previous->begin) + ", " +
                             std::to_string(previous->end) + ")");
        if (t.begin > cursor)
            throw InputError(tensor_place(o, t.name) + ": data starts at " +
                             std::to_string(t.begin) + " but the previous tensor ends at " +
                             std::to_string(cursor) + " (a hole in the data section)");
        cursor = t.end;
        previous = &t;
    }
    if (cursor != data_size)
        throw InputError(o + ": " + std::to_string(data_size - cursor) +
                         " bytes after the last tensor's data (the header does not describe them)");
    for (std::size_t i = 0; i < tensors_.size(); ++i) index_[tensors_[i].name] = i;

    if (!options.check_finite) return;
    for (const TensorInfo& t : tensors_) {
        const std::uint8_t* p = data(t);
        const std::size_t n = static_cast<std::size_t>(t.numel());
        std::size_t bad = n;
        // Exponent bits all set means Inf or NaN, for every IEEE format.
        switch (t.dtype) {
        case DType::kF32:
            for (std::size_t i = 0; i < n && bad == n; ++i) {
                std::uint32_t u;
                std::memcpy(&u, p + 4 * i, 4);
                if ((u & 0x7F800000u) == 0x7F800000u) bad = i;
            }
            break;
        case DType::kF16:
        case DType::kBF16: {
            const std::uint16_t mask = t.dtype == DType::kF16 ? 0x7C00 : 0x7F80;
            for (std::size_t i = 0; i < n && bad == n; ++i) {
                std::uint16_t u;
                std::memcpy(&u, p + 2 * i, 2);
                if ((u & mask) == mask) bad = i;
            }
            break;
        }
        case DType::kF64:
            for (std::size_t i = 0; i < n && bad == n; ++i) {
                std::uint64_t u;
                std::memcpy(&u, p + 8 * i, 8);
                if ((u & 0x7FF0000000000000ull) == 0x7FF0000000000000ull) bad = i;
            }
            break;
        default:
            break;
        }
        if (bad != n) {
            const std::vector<float> v = to_float32(t);
            throw InputError(tensor_place(o, t.name) + ": non-finite value " +
                             (std::isnan(v[bad]) ? std::string("NaN") : std::string(v[bad] > 0 ? "+Inf" : "-Inf")) +
                             " at flat index " + std::to_string(bad) + " of shape " +
                             shape_to_string(t.shape));
        }
    }
}

const TensorInfo* SafeTensors::find(const std::string& name) const {
    auto it = index_.find(name);
    return it == index_.end() ? nullptr : &tensors_[it->second];
}

const TensorInfo& SafeTensors::at(const std::string& name) const {
    const TensorInfo* t = find(name);
    if (!t) throw InputError(tensor_place(origin_, name) + " not found");
    return *t;
}

const std::uint8_t* SafeTensors::data(const TensorInfo& tensor) const {
    return bytes_ + data_start_ + tensor.begin;
}

std::vector<float> SafeTensors::to_float32(const TensorInfo& t) const {
    const std::size_t n = static_cast<std::size_t>(t.numel());
    std::vector<float> out(n);
    const std::uint8_t* p = data(t);
    switch (t.dtype) {
    case DType::kF32:
        if (n) std::memcpy(out.data(), p, 4 * n);
        break;
    case DType::kF16:
    case DType::kBF16:
        for (std::size_t i = 0; i < n; ++i) {
            std::uint16_t u;
            std::memcpy(&u, p + 2 * i, 2);
            out[i] = t.dtype == DType::kF16 ? float_from_f16(u) : float_from_bf16(u);
        }
        break;
    case DType::kF64:
        for (std::size_t i = 0; i < n; ++i) {
            double d;
            std::memcpy(&d, p + 8 * i, 8);
            out[i] = static_cast<float>(d);
        }
        break;
    default:
        throw InputError(tensor_place(origin_, t.name) + ": dtype " + dtype_name(t.dtype) +
                         " is not a floating-point type");
    }
    return out;
}

std::vector<std::int64_t> SafeTensors::to_int64(const TensorInfo& t) const {
    const std::size_t n = static_cast<std::size_t>(t.numel());
    std::vector<std::int64_t> out(n);
    const std::uint8_t* p = data(t);
    for (std::size_t i = 0; i < n; ++i) {
        switch (t.dtype) {
        case DType::kI64: { std::int64_t v; std::memcpy(&v, p + 8 * i, 8); out[i] = v; break; }
        case DType::kI32: { std::int32_t v; std::memcpy(&v, p + 4 * i, 4); out[i] = v; break; }
        case DType::kI16: { std::int16_t v; std::memcpy(&v, p + 2 * i, 2); out[i] = v; break; }
        case DType::kI8: out[i] = static_cast<std::int8_t>(p[i]); break;
        case DType::kU8:
        case DType::kBool: out[i] = p[i]; break;
        default:
            throw InputError(tensor_place(origin_, t.name) + ": dtype " + dtype_name(t.dtype) +
                             " is not an integer type");
        }
    }
    return out;
}

// [SECTION] writer

void SafeTensorsWriter::add(const std::string& name, DType dtype,
                            const std::vector<std::int64_t>& shape, const void* data,
                            std::size_t nbytes) {
    if (name.empty() || name == "__metadata__")
        throw std::invalid_argument("safetensors: invalid tensor name '" + name + "'");
    for (const Pending& p : tensors_)
        if (p.name == name) throw std::invalid_argument("safetensors: duplicate tensor '" + name + "'");
    std::size_t numel = 1;
    for (std::int64_t d : shape) {
        if (d < 0) throw std::invalid_argument("safetensors: negative dimension in '" + name + "'");
        numel *= static_cast<std::size_t>(d);
    }
    if (numel * dtype_size(dtype) != nbytes)
        throw std::invalid_argument("safetensors: tensor '" + name + "' has " +
                                    std::to_string(nbytes) + " bytes, shape " +
                                    shape_to_string(shape) + " needs " +
                                    std::to_string(numel * dtype_size(dtype)));
    tensors_.push_back({name, dtype, shape, std::string(static_cast<const char*>(data), nbytes)});
}

void SafeTensorsWriter::add_f32(const std::string& name, const std::vector<std::int64_t>& shape,
                                const float* data) {
    std::size_t numel = 1;
    for (std::int64_t d : shape) numel *= static_cast<std::size_t>(std::max<std::int64_t>(d, 0));
    add(name, DType::kF32, shape, data, numel * 4);
}

void SafeTensorsWriter::add_i64(const std::string& name, const std::vector<std::int64_t>& shape,
                                const std::int64_t* data) {
    std::size_t numel = 1;
    for (std::int64_t d : shape) numel *= static_cast<std::size_t>(std::max<std::int64_t>(d, 0));
    add(name, DType::kI64, shape, data, numel * 8);
}

void SafeTensorsWriter::set_metadata(const std::string& key, const std::string& value) {
    metadata_[key] = value;
}

std::string SafeTensorsWriter::serialize() const {
    std::vector<const Pending*> order;
    for (const Pending& p : tensors_) order.push_back(&p);
    std::stable_sort(order.begin(), order.end(), [](const Pending* a, const Pending* b) {
        return dtype_size(a->dtype) > dtype_size(b->dtype);
    });
    nlohmann::json header = nlohmann::json::object();
    std::size_t offset = 0;
    for (const Pending* p : order) {
        header[p->name] = {{"dtype", dtype_name(p->dtype)},
                           {"shape", p->shape},
                           {"data_offsets", {offset, offset + p->bytes.size()}}};
        offset += p->bytes.size();
    }
    if (!metadata_.empty()) header["__metadata__"] = metadata_;
    std::string text = header.dump();
    text.append((8 - (text.size() % 8)) % 8, ' ');
    std::string out;
    out.reserve(8 + text.size() + offset);
    const std::uint64_t n = text.size();
    for (int i = 0; i < 8; ++i) out.push_back(static_cast<char>((n >> (8 * i)) & 0xFF));
    out += text;
    for (const Pending* p : order) out += p->bytes;
    return out;
}

void SafeTensorsWriter::write(const std::string& path) const { write_file_atomically(path, serialize()); }

}  // namespace tv
