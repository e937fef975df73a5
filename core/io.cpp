#include "core/io.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <map>
#include <set>
#include <unordered_set>

#include <H5Cpp.h>
#include <fmt/format.h>

#include "core/atomic_file.hpp"
#include "core/csv.hpp"
#include "core/error.hpp"
#include "core/h5.hpp"
#include "core/isolate.hpp"

namespace hvi::io {

namespace fs = std::filesystem;

namespace {

// Sampling is uniform when every step is within this fraction of the mean step;
// the slack absorbs the rounding of times printed with ~9 significant digits.
constexpr double kUniformTolerance = 1e-3;

std::string format_double(double v) {
  return fmt::format("{:.10g}", v);
}

double uniform_step(const std::vector<double>& t, const std::string& file,
                    const std::vector<std::size_t>& lines) {
  if (t.size() < 2)
    throw InputError(file, "expected at least 2 samples, got " + std::to_string(t.size()));
  const double dt = (t.back() - t.front()) / static_cast<double>(t.size() - 1);
  if (!(dt > 0.0)) throw InputError(file, "time column must increase");
  // Against the first step, so the message points at the line where sampling changes.
  const double first = t[1] - t[0];
  for (std::size_t k = 1; k < t.size(); ++k) {
    const double step = t[k] - t[k - 1];
    if (std::abs(step - first) > kUniformTolerance * dt) {
      const std::string where = lines.empty() ? file : file + ":" + std::to_string(lines[k]);
      throw InputError(
          where,
          fmt::format("non-uniform sampling: step {:.6g} s after steps of {:.6g} s", step, first));
    }
  }
  return dt;
}

void check_unique_trace_ids(const TraceSet& set, const std::string& file) {
  std::unordered_set<std::string> seen;
  for (const auto& t : set.traces) {
    check_id(t.id, file);
    if (!seen.insert(t.id).second) throw InputError(file, "duplicate trace id '" + t.id + "'");
  }
}

bool has_extension(const fs::path& path, std::initializer_list<const char*> exts) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  return std::any_of(exts.begin(), exts.end(), [&](const char* e) { return ext == e; });
}

}  // namespace

std::string gauge_id(const std::string& trace_id) {
  for (const char* suffix : {".top", ".bottom"}) {
    const std::string s(suffix);
    if (trace_id.size() > s.size() &&
        trace_id.compare(trace_id.size() - s.size(), s.size(), s) == 0)
      return trace_id.substr(0, trace_id.size() - s.size());
  }
  return trace_id;
}

void check_id(const std::string& id, const std::string& where) {
  if (id.empty()) throw InputError(where, "empty id");
  if (id.size() > 256) throw InputError(where, "an id longer than 256 characters");
  if (id == "." || id == "..") throw InputError(where, "id '" + id + "' (expected a name)");
  for (const char c : id)
    if (c == '/' || c == ',' || c == '"' || static_cast<unsigned char>(c) < 0x20 || c == 0x7f)
      throw InputError(
          where, "id '" + one_line(id, 80) + "' holds a '/', ',', '\"' or a control character");
}

namespace {
// Two sensors closer than a nanometre are one sensor given twice.
void check_apart(const std::vector<Sensor>& placed, const Sensor& s, const std::string& where) {
  for (const auto& other : placed)
    if (std::hypot(other.y_m - s.y_m, other.z_m - s.z_m) < 1e-9)
      throw InputError(where, "sensor '" + s.id + "' coincides with sensor '" + other.id + "'");
}
}  // namespace

std::vector<Sensor> read_sensors(const fs::path& path) {
  const CsvTable table = read_csv(path);
  expect_header(table, {"id", "y_m", "z_m"});
  if (table.rows.empty()) throw InputError(table.file, "no sensors");
  std::vector<Sensor> sensors;
  std::unordered_set<std::string> ids;
  for (const auto& row : table.rows) {
    Sensor s{row.cells[0], parse_number(table, row, 1), parse_number(table, row, 2)};
    const std::string where = table.file + ":" + std::to_string(row.line);
    check_id(s.id, where);
    if (!ids.insert(s.id).second) throw InputError(where, "duplicate sensor id '" + s.id + "'");
    check_apart(sensors, s, where);
    sensors.push_back(std::move(s));
  }
  return sensors;
}

void write_sensors(const fs::path& path, const std::vector<Sensor>& sensors) {
  std::string text = "id,y_m,z_m\n";
  for (const auto& s : sensors)
    text += fmt::format("{},{},{}\n", s.id, format_double(s.y_m), format_double(s.z_m));
  write_text(path, text);
}

TraceSet read_traces(const fs::path& path) {
  if (has_extension(path, {".h5", ".hdf5"})) return read_traces_h5(path);
  return read_traces_csv(path);
}

TraceSet read_traces(const std::vector<fs::path>& paths) {
  if (paths.empty()) throw InputError("traces", "no traces file given");
  TraceSet merged = read_traces(paths.front());
  for (std::size_t i = 1; i < paths.size(); ++i) {
    TraceSet next = read_traces(paths[i]);
    const std::string pair = paths[i].string() + " vs " + paths.front().string();
    if (std::abs(next.dt_s - merged.dt_s) > kUniformTolerance * merged.dt_s)
      throw InputError(paths[i].string(),
                       fmt::format("sampling rate {:.6g} Hz differs from {:.6g} Hz of {}",
                                   1.0 / next.dt_s, 1.0 / merged.dt_s, paths.front().string()));
    if (std::abs(next.t0_s - merged.t0_s) > kUniformTolerance * merged.dt_s ||
        next.samples() != merged.samples())
      throw InputError(paths[i].string(), "time base (start or length) differs from " +
                                              paths.front().string() + " (" + pair + ")");
    for (auto& t : next.traces) merged.traces.push_back(std::move(t));
    check_unique_trace_ids(merged, paths[i].string());
  }
  return merged;
}

void write_traces(const fs::path& path, const TraceSet& traces) {
  if (has_extension(path, {".h5", ".hdf5"}))
    write_traces_h5(path, traces);
  else
    write_traces_csv(path, traces);
}

TraceSet read_traces_csv(const fs::path& path) {
  const CsvTable table = read_csv(path);
  if (table.header.empty() || table.header[0] != "time_s")
    throw InputError(table.file, 1, "expected header 'time_s,<id>,...'");
  if (table.header.size() < 2) throw InputError(table.file, 1, "no trace columns after time_s");
  TraceSet set;
  for (std::size_t c = 1; c < table.header.size(); ++c) set.traces.push_back({table.header[c], {}});
  check_unique_trace_ids(set, table.file + ":1");
  std::vector<double> time;
  std::vector<std::size_t> lines;
  time.reserve(table.rows.size());
  for (auto& trace : set.traces) trace.samples.reserve(table.rows.size());
  for (const auto& row : table.rows) {
    time.push_back(parse_number(table, row, 0));
    lines.push_back(row.line);
    for (std::size_t c = 1; c < row.cells.size(); ++c)
      set.traces[c - 1].samples.push_back(parse_number(table, row, c));
  }
  set.dt_s = uniform_step(time, table.file, lines);
  set.t0_s = time.front();
  return set;
}

void write_traces_csv(const fs::path& path, const TraceSet& set) {
  std::string text = "time_s";
  for (const auto& t : set.traces) text += "," + t.id;
  text += "\n";
  const std::size_t n = set.samples();
  text.reserve(text.size() + n * (set.traces.size() + 1) * 14);
  for (std::size_t k = 0; k < n; ++k) {
    fmt::format_to(std::back_inserter(text), "{:.10g}", set.time(k));
    for (const auto& t : set.traces)
      fmt::format_to(std::back_inserter(text), ",{:.8g}", t.samples[k]);
    text += '\n';
  }
  write_text(path, text);
}

namespace {

// One finite number stored as an attribute (a corrupt type size would have
// HDF5 allocate for it whatever the file says).
double read_number_attribute(const H5::H5Object& obj, const std::string& name,
                             const std::string& file, const std::string& where) {
  H5::Attribute a = obj.openAttribute(name);
  const H5T_class_t type = a.getTypeClass();
  const std::size_t element = a.getDataType().getSize();
  if ((type != H5T_FLOAT && type != H5T_INTEGER) || element == 0 || element > 16 ||
      a.getSpace().getSimpleExtentNpoints() != 1)
    throw InputError(file, where + ": attribute " + name + " is not one number");
  double v = 0.0;
  a.read(H5::PredType::NATIVE_DOUBLE, &v);
  if (!std::isfinite(v)) throw InputError(file, where + ": attribute " + name + " is not finite");
  return v;
}

// Variable-length strings live in global heap collections, and HDF5 1.10 trusts
// them: it loops for ever on a corrupt object list (an object of size 0 before
// the end), dereferences an object index the collection does not hold, and
// allocates whatever length a string element claims. So the collections a
// contiguous string dataset points at are walked here first, by the file
// format's layout: element = length (4) + collection address (8) + object index
// (4); collection = "GCOL", version, 3 reserved, size (8), then objects of index
// (2), references (2), reserved (4), size (8) and data padded to 8 bytes, object
// 0 being the free space that ends it. Every element must name an object its
// collection holds, no shorter than the element says.
void check_string_heaps(const H5::DataSet& ds, hsize_t count, const std::string& file) {
  const haddr_t at = H5Dget_offset(ds.getId());
  if (at == HADDR_UNDEF || count == 0) return;  // chunked or empty: nothing contiguous to walk
  std::ifstream in(file, std::ios::binary);
  in.seekg(0, std::ios::end);
  const auto size = static_cast<std::uint64_t>(in.tellg());
  auto read = [&](std::uint64_t where, std::size_t n) {
    std::string b(n, '\0');
    if (where > size || n > size - where) return std::string();
    in.seekg(static_cast<std::streamoff>(where));
    in.read(b.data(), static_cast<std::streamsize>(n));
    return in ? b : std::string();
  };
  auto uint = [](const std::string& b, std::size_t o, int bytes) {
    std::uint64_t v = 0;
    for (int k = bytes - 1; k >= 0; --k) v = v << 8 | static_cast<unsigned char>(b[o + k]);
    return v;
  };
  const std::string corrupt = "/ids: a corrupt string heap";
  const std::string elements = read(at, 16 * count);
  if (elements.empty()) throw InputError(file, "/ids: its data lies outside the file");
  std::map<std::uint64_t, std::map<std::uint64_t, std::uint64_t>> objects;  // heap -> index -> size
  for (hsize_t i = 0; i < count; ++i) {
    const std::uint64_t length = uint(elements, 16 * i, 4);
    const std::uint64_t heap = uint(elements, 16 * i + 4, 8);
    const std::uint64_t index = uint(elements, 16 * i + 12, 4);
    if (heap == 0 && index == 0 && length == 0) continue;  // HDF5's null string
    auto [found, fresh] = objects.try_emplace(heap);
    if (fresh) {
      const std::string head = read(heap, 16);
      if (head.size() != 16 || head.compare(0, 4, "GCOL") != 0)
        throw InputError(file, "/ids: a string points outside its heap (corrupt file)");
      const std::uint64_t heap_size = uint(head, 8, 8);
      if (heap_size < 16 || heap_size > size - heap)
        throw InputError(file, "/ids: a string heap runs past the end of the file");
      const std::string body = read(heap, heap_size);
      std::uint64_t o = 16;
      while (o + 16 <= heap_size) {  // else no room for another object header: the end
        const std::uint64_t object_index = uint(body, o, 2);
        const std::uint64_t object_size = uint(body, o + 8, 8);
        if (object_index == 0) {  // free space: the rest of the collection, its header included
          if (object_size != heap_size - o) throw InputError(file, corrupt);
          break;
        }
        if (object_size > heap_size) throw InputError(file, corrupt);
        const std::uint64_t next = o + 16 + (object_size + 7) / 8 * 8;
        if (object_size == 0 || next <= o || next > heap_size ||
            !found->second.emplace(object_index, object_size).second)
          throw InputError(file, corrupt);
        o = next;
      }
    }
    const auto object = found->second.find(index);
    if (object == found->second.end() || length > object->second)
      throw InputError(
          file, "/ids[" + std::to_string(i) + "]: the string is not in its heap (corrupt file)");
  }
}

// /ids as written by hvi (variable-length ASCII), by h5py (variable-length
// UTF-8) or as fixed-length strings.
std::vector<std::string> read_ids(H5::H5File& h5, const std::string& file) {
  H5::DataSet ds = h5.openDataSet("/ids");
  H5::DataSpace space = ds.getSpace();
  if (space.getSimpleExtentNdims() != 1) throw InputError(file, "/ids: expected a 1-D dataset");
  hsize_t m = 0;
  space.getSimpleExtentDims(&m);
  if (ds.getTypeClass() != H5T_STRING) throw InputError(file, "/ids: expected strings");
  if (m > 100000) throw InputError(file, "/ids: more than 100000 traces");
  H5::StrType stored = ds.getStrType();
  // Every element is stored (fixed strings inline, variable ones as heap ids):
  // a corrupt count would otherwise send HDF5 through its heap m times.
  if (m > 0 && ds.getStorageSize() < m * std::max<std::size_t>(stored.getSize(), 1))
    throw InputError(file, "/ids: declares " + std::to_string(m) + " ids but stores " +
                               std::to_string(ds.getStorageSize()) + " bytes");
  std::vector<std::string> ids;
  if (stored.isVariableStr()) {
    check_string_heaps(ds, m, file);
    H5::StrType mem(H5::PredType::C_S1, H5T_VARIABLE);
    mem.setCset(stored.getCset());
    // HDF5 mallocs each string, also when the read fails half way: free them all.
    struct Strings {
      std::vector<char*> p;
      ~Strings() {
        for (char* s : p) std::free(s);
      }
    } raw{std::vector<char*>(m, nullptr)};
    if (m) ds.read(raw.p.data(), mem);
    for (char* s : raw.p) ids.emplace_back(s ? s : "");
  } else {
    const std::size_t len = stored.getSize();
    if (len == 0 || len > 4096) throw InputError(file, "/ids: bad string length");
    std::vector<char> buf(m * len);
    if (m) ds.read(buf.data(), stored);
    for (hsize_t i = 0; i < m; ++i) {
      std::string s(buf.data() + i * len, len);
      s.erase(std::find(s.begin(), s.end(), '\0'), s.end());
      while (!s.empty() && s.back() == ' ') s.pop_back();
      ids.push_back(s);
    }
  }
  return ids;
}

// The simulator's gauges.h5 (sim/output/gauges_h5.hpp): /sensors/<id>/{top,bottom}/eps_path.
TraceSet read_gauges_layout(H5::H5File& h5, const std::string& file) {
  TraceSet set;
  const std::vector<double> time = read_numbers(h5, "/time_s", file);
  H5::Group sensors = h5.openGroup("/sensors");
  const hsize_t count = sensors.getNumObjs();
  if (count > 100000) throw InputError(file, "/sensors: too many gauges");
  for (hsize_t i = 0; i < count; ++i) {
    const std::string id = sensors.getObjnameByIdx(i);
    for (const char* face : {"top", "bottom"}) {
      const std::string name = "/sensors/" + id + "/" + face + "/eps_path";
      if (!h5.nameExists("/sensors/" + id + "/" + face) || !h5.nameExists(name)) continue;
      Trace t{id + "." + face, read_numbers(h5, name, file), std::nullopt};
      if (t.samples.size() != time.size())
        throw InputError(
            file, name + ": expected " + std::to_string(time.size()) + " samples like /time_s");
      set.traces.push_back(std::move(t));
    }
  }
  if (set.traces.empty())
    throw InputError(file, "gauges file holds no sensor strain (no gauge was covered)");
  set.dt_s = uniform_step(time, file, {});
  set.t0_s = time.front();
  return set;
}

}  // namespace

// HDF5 layout (readable with h5py):
//   /time_s        float64 [N]   sample times
//   /ids           string  [M]   trace ids in column order
//   /traces/<id>   float64 [N]   one dataset per trace (attribute trigger_s when stated)
//   attributes on /: t0_s, dt_s (float64)
// The simulator's gauges.h5 (no /ids, a /sensors group) is read too.
TraceSet read_traces_h5_in_process(const fs::path& path) {
  const std::string file = path.string();
  check_input_file(path);
  H5::Exception::dontPrint();
  TraceSet set;
  try {
    if (!H5::H5File::isHdf5(file)) throw InputError(file, "not an HDF5 file");
    H5::H5File h5(file, H5F_ACC_RDONLY);
    if (!h5.nameExists("/ids") && h5.nameExists("/sensors")) {
      set = read_gauges_layout(h5, file);
    } else {
      if (!h5.nameExists("/ids") || !h5.nameExists("/time_s"))
        throw InputError(file,
                         "not an hvi traces file (needs /time_s and /ids, or a "
                         "simulator gauges file with /sensors)");
      const std::vector<double> time = read_numbers(h5, "/time_s", file);
      const std::vector<std::string> ids = read_ids(h5, file);
      if (ids.empty()) throw InputError(file, "no traces in /ids");
      for (const auto& id : ids) {
        check_id(id, file + ": /ids");
        const std::string name = "/traces/" + id;
        if (id.find('/') != std::string::npos || !h5.nameExists(name))
          throw InputError(file, "/ids names '" + id + "' but there is no " + name);
        Trace t{id, read_numbers(h5, name, file), std::nullopt};
        if (t.samples.size() != time.size())
          throw InputError(
              file, name + ": expected " + std::to_string(time.size()) + " samples like /time_s");
        H5::DataSet ds = h5.openDataSet(name);
        if (ds.attrExists("trigger_s"))
          t.trigger_s = read_number_attribute(ds, "trigger_s", file, name);
        set.traces.push_back(std::move(t));
      }
      for (std::size_t k = 0; k < time.size(); ++k)
        if (!std::isfinite(time[k]))
          throw InputError(file, "/time_s[" + std::to_string(k) + "]: not a finite number");
      set.dt_s = uniform_step(time, file, {});
      set.t0_s = time.front();
    }
  } catch (const H5::Exception& e) {
    throw InputError(file, "not an hvi traces HDF5 file (" + e.getDetailMsg() + ")");
  }
  check_unique_trace_ids(set, file);
  for (const auto& t : set.traces)
    for (std::size_t k = 0; k < t.samples.size(); ++k)
      if (!std::isfinite(t.samples[k]))
        throw InputError(file,
                         "/traces/" + t.id + "[" + std::to_string(k) + "]: not a finite number");
  return set;
}

void write_traces_h5(const fs::path& path, const TraceSet& set) {
  write_h5_atomically(path, [&](H5::H5File& h5) {
    const hsize_t n = set.samples();
    auto write_vector = [&](H5::H5Location& where, const std::string& name, const double* data) {
      H5::DataSpace space(1, &n);
      H5::DataSet ds =
          where.createDataSet(name, H5::PredType::IEEE_F64LE, space, untimed_dataset());
      ds.write(data, H5::PredType::NATIVE_DOUBLE);
    };
    std::vector<double> time(n);
    for (hsize_t k = 0; k < n; ++k) time[k] = set.time(k);
    write_vector(h5, "time_s", time.data());
    const hsize_t m = set.traces.size();
    std::vector<const char*> ids;
    for (const auto& t : set.traces) ids.push_back(t.id.c_str());
    H5::StrType str_type(H5::PredType::C_S1, H5T_VARIABLE);
    H5::DataSpace id_space(1, &m);
    h5.createDataSet("ids", str_type, id_space, untimed_dataset()).write(ids.data(), str_type);
    H5::Group group = h5.createGroup("traces");
    for (const auto& t : set.traces) {
      write_vector(group, t.id, t.samples.data());
      if (t.trigger_s) {
        H5::DataSpace scalar;
        group.openDataSet(t.id)
            .createAttribute("trigger_s", H5::PredType::IEEE_F64LE, scalar)
            .write(H5::PredType::NATIVE_DOUBLE, &*t.trigger_s);
      }
    }
    H5::DataSpace scalar;
    h5.openGroup("/")
        .createAttribute("t0_s", H5::PredType::IEEE_F64LE, scalar)
        .write(H5::PredType::NATIVE_DOUBLE, &set.t0_s);
    h5.openGroup("/")
        .createAttribute("dt_s", H5::PredType::IEEE_F64LE, scalar)
        .write(H5::PredType::NATIVE_DOUBLE, &set.dt_s);
  });
}

void check_traces_match_sensors(const TraceSet& traces, const std::vector<Sensor>& sensors,
                                const fs::path& traces_path) {
  std::set<std::string> ids;
  for (const auto& s : sensors) ids.insert(s.id);
  for (const auto& t : traces.traces)
    if (!ids.count(gauge_id(t.id)))
      throw InputError(traces_path.string(),
                       "trace '" + t.id + "' names no sensor in the sensors file");
}

std::vector<Arrival> read_arrivals(const fs::path& path) {
  const CsvTable table = read_csv(path);
  expect_header(table, {"id", "arrival_s", "quality"});
  if (table.rows.empty()) throw InputError(table.file, "no arrivals");
  std::vector<Arrival> arrivals;
  std::unordered_set<std::string> ids;
  for (const auto& row : table.rows) {
    const std::string where = table.file + ":" + std::to_string(row.line);
    Arrival a;
    a.id = row.cells[0];
    check_id(a.id, where);
    if (!ids.insert(a.id).second) throw InputError(where, "duplicate arrival id '" + a.id + "'");
    a.quality = parse_number(table, row, 2);
    if (a.quality < 0.0 || a.quality > 1.0)
      throw InputError(where, "column 'quality': expected a number in [0, 1]");
    if (row.cells[1].empty()) {
      if (a.quality != 0.0)
        throw InputError(where, "column 'arrival_s' is empty (no pick): quality must be 0");
    } else {
      a.arrival_s = parse_number(table, row, 1);
    }
    arrivals.push_back(std::move(a));
  }
  return arrivals;
}

void write_arrivals(const fs::path& path, const std::vector<Arrival>& arrivals) {
  std::string text = "id,arrival_s,quality\n";
  for (const auto& a : arrivals)
    text += fmt::format("{},{},{:.4f}\n", a.id, a.arrival_s ? format_double(*a.arrival_s) : "",
                        a.quality);
  write_text(path, text);
}

// The processor time a sound HDF5 file of this size can take to parse (30 s,
// plus 1 s per 10 MB for inflating compressed datasets): more is a loop.
namespace {
double parse_budget_s(const fs::path& path) {
  std::error_code ec;
  const auto bytes = fs::file_size(path, ec);
  return 30.0 + (ec ? 0.0 : static_cast<double>(bytes) / 10e6);
}
}  // namespace

// HDF5 parses in a child process (core/isolate.hpp): a file that crashes the
// library is then a one-line error like any other bad input.
TraceSet read_traces_h5(const fs::path& path) {
  const std::string file = path.string();
  std::string bytes = run_isolated(file,
                                   [&] {
                                     const TraceSet set = read_traces_h5_in_process(path);
                                     ByteWriter out;
                                     out.f64(set.t0_s);
                                     out.f64(set.dt_s);
                                     out.u64(set.traces.size());
                                     for (const auto& t : set.traces) {
                                       out.text(t.id);
                                       out.u64(t.trigger_s.has_value());
                                       out.f64(t.trigger_s.value_or(0.0));
                                       out.u64(t.samples.size());
                                       out.f64s(t.samples.data(), t.samples.size());
                                     }
                                     return std::move(out.bytes());
                                   },
                                   {.cpu_seconds = parse_budget_s(path)});
  ByteReader in(std::move(bytes), file);
  TraceSet set;
  set.t0_s = in.f64();
  set.dt_s = in.f64();
  const auto count = in.u64();
  if (count > in.room(32)) throw std::runtime_error(file + ": inconsistent answer from the parser");
  set.traces.resize(count);
  for (auto& t : set.traces) {
    t.id = in.text();
    const bool triggered = in.u64() != 0;
    const double trigger = in.f64();
    if (triggered) t.trigger_s = trigger;
    const auto n = in.u64();
    if (n > in.room(sizeof(double)))
      throw std::runtime_error(file + ": inconsistent answer from the parser");
    t.samples.resize(n);
    in.f64s(t.samples.data(), n);
  }
  return set;
}

// The gauges of a simulation (sim/output/gauges_h5.hpp): /sensors/<id> with
// attributes y_m, z_m.
std::vector<Sensor> read_gauge_sensors_h5_in_process(const fs::path& path) {
  const std::string file = path.string();
  check_input_file(path);
  H5::Exception::dontPrint();
  std::vector<Sensor> sensors;
  try {
    if (!H5::H5File::isHdf5(file)) throw InputError(file, "not an HDF5 file");
    H5::H5File h5(file, H5F_ACC_RDONLY);
    if (!h5.nameExists("/sensors")) throw InputError(file, "no /sensors group (not a gauges.h5)");
    H5::Group group = h5.openGroup("/sensors");
    const hsize_t count = group.getNumObjs();
    if (count > 100000) throw InputError(file, "/sensors: more than 100000 gauges");
    for (hsize_t i = 0; i < count; ++i) {
      const std::string id = group.getObjnameByIdx(i);
      const std::string where = "/sensors/" + id;
      check_id(id, file + ": " + where);
      if (group.childObjType(id) != H5O_TYPE_GROUP)
        throw InputError(file, where + ": expected a group");
      H5::Group g = group.openGroup(id);
      Sensor s{id, read_number_attribute(g, "y_m", file, where),
               read_number_attribute(g, "z_m", file, where)};
      check_apart(sensors, s, file + ": " + where);
      sensors.push_back(std::move(s));
    }
  } catch (const H5::Exception& e) {
    throw InputError(file, "cannot read gauge positions (" + e.getDetailMsg() + ")");
  }
  if (sensors.empty()) throw InputError(file, "no sensors in /sensors");
  return sensors;
}

std::vector<Sensor> read_gauge_sensors_h5(const fs::path& path) {
  const std::string file = path.string();
  std::string bytes = run_isolated(file,
                                   [&] {
                                     ByteWriter out;
                                     const auto sensors = read_gauge_sensors_h5_in_process(path);
                                     out.u64(sensors.size());
                                     for (const auto& s : sensors) {
                                       out.text(s.id);
                                       out.f64(s.y_m);
                                       out.f64(s.z_m);
                                     }
                                     return std::move(out.bytes());
                                   },
                                   {.cpu_seconds = parse_budget_s(path)});
  ByteReader in(std::move(bytes), file);
  const auto count = in.u64();
  if (count > in.room(24)) throw std::runtime_error(file + ": inconsistent answer from the parser");
  std::vector<Sensor> sensors(count);
  for (auto& s : sensors) {
    s.id = in.text();
    s.y_m = in.f64();
    s.z_m = in.f64();
  }
  return sensors;
}

}  // namespace hvi::io
