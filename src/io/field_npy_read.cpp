// The .npy reader of the field files (io/field_file.hpp): a strict header, C or Fortran order,
// float32 or float64; the writers are in field_file.cpp.
#include "io/field_file.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <vector>

#include "core/error.hpp"
#include "io/input_file.hpp"
#include "io/atomic_file.hpp"

namespace greenpack {

namespace {

// The header of a .npy file: dtype, order and shape, parsed strictly (the
// dictionary numpy writes and nothing else), and where the data starts.
struct NpyHeader {
  bool f32 = false, fortran = false;
  std::vector<std::size_t> shape;
  std::size_t data_offset = 0;
};

class DictParser {
 public:
  DictParser(const std::string& text, const std::string& path) : s_(text), path_(path) {}

  NpyHeader parse() {
    NpyHeader h;
    bool descr = false, order = false, shape = false;
    skip();
    expect('{');
    for (;;) {
      skip();
      if (peek() == '}') break;
      const std::string key = string_literal();
      skip();
      expect(':');
      skip();
      if (key == "descr") {
        if (descr) fail("'descr' is given twice");
        const std::string d = string_literal();
        if (d != "<f4" && d != "<f8")
          fail("dtype '" + d + "' is not read (expected '<f4' or '<f8': little-endian float32 or float64)");
        h.f32 = d == "<f4";
        descr = true;
      } else if (key == "fortran_order") {
        if (order) fail("'fortran_order' is given twice");
        if (s_.compare(at_, 4, "True") == 0) h.fortran = true, at_ += 4;
        else if (s_.compare(at_, 5, "False") == 0) h.fortran = false, at_ += 5;
        else fail("'fortran_order' is neither True nor False");
        order = true;
      } else if (key == "shape") {
        if (shape) fail("'shape' is given twice");
        h.shape = tuple();
        shape = true;
      } else {
        fail("unexpected key '" + key + "' (a numpy header holds descr, fortran_order and shape)");
      }
      skip();
      if (peek() == ',') { ++at_; continue; }
      if (peek() != '}') fail("expected ',' or '}' after the value of '" + key + "'");
    }
    ++at_;
    for (; at_ < s_.size(); ++at_)
      if (s_[at_] != ' ' && s_[at_] != '\n' && s_[at_] != '\t') fail("unexpected text after the header dictionary");
    if (!descr || !order || !shape)
      fail(std::string("the header has no '") + (!descr ? "descr" : !order ? "fortran_order" : "shape") + "'");
    return h;
  }

 private:
  [[noreturn]] void fail(const std::string& why) const { throw Error(path_ + ": bad .npy header: " + why); }
  char peek() const { return at_ < s_.size() ? s_[at_] : '\0'; }
  void skip() {
    while (at_ < s_.size() && (s_[at_] == ' ' || s_[at_] == '\t' || s_[at_] == '\n')) ++at_;
  }
  void expect(char c) {
    if (peek() != c) fail(std::string("expected '") + c + "'");
    ++at_;
  }
  std::string string_literal() {
    const char q = peek();
    if (q != '\'' && q != '"') fail("expected a quoted key or dtype");
    const std::size_t e = s_.find(q, at_ + 1);
    if (e == std::string::npos) fail("unterminated string");
    std::string v = s_.substr(at_ + 1, e - at_ - 1);
    at_ = e + 1;
    return v;
  }
  std::vector<std::size_t> tuple() {
    std::vector<std::size_t> dims;
    expect('(');
    for (;;) {
      skip();
      if (peek() == ')') break;
      if (peek() < '0' || peek() > '9') fail("the shape holds something other than non-negative integers");
      std::size_t d = 0;
      while (peek() >= '0' && peek() <= '9') {
        d = d * 10 + std::size_t(s_[at_++] - '0');
        if (d > (std::size_t(1) << 40)) fail("a dimension of the shape is absurdly large");
      }
      dims.push_back(d);
      skip();
      if (peek() == ',') { ++at_; continue; }
      if (peek() != ')') fail("expected ',' or ')' in the shape");
    }
    ++at_;
    if (dims.size() > 32) fail("the shape has more than 32 dimensions");
    return dims;
  }

  const std::string& s_;
  const std::string& path_;
  std::size_t at_ = 0;
};

std::string shape_text(const std::vector<std::size_t>& d) {
  std::string t = "(";
  for (std::size_t k = 0; k < d.size(); ++k) t += (k ? ", " : "") + std::to_string(d[k]);
  return t + (d.size() == 1 ? ",)" : ")");
}

}  // namespace

std::vector<double> read_field_npy(const std::string& path, std::vector<std::size_t>* shape) {
  check_input_file(path, "the field file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error("cannot read " + path);
  const std::string all((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (all.size() < 10 || all.compare(0, 6, "\x93NUMPY") != 0) throw Error(path + " is not a .npy file (bad magic)");
  const unsigned major = static_cast<unsigned char>(all[6]), minor = static_cast<unsigned char>(all[7]);
  if (major < 1 || major > 3 || minor != 0)
    throw Error(path + ": .npy format version " + std::to_string(major) + "." + std::to_string(minor) +
                " is not read (1.0, 2.0 and 3.0 are)");
  std::size_t hlen = 0, start = 0;
  if (major == 1) {
    hlen = static_cast<unsigned char>(all[8]) | std::size_t(static_cast<unsigned char>(all[9])) << 8;
    start = 10;
  } else {
    if (all.size() < 12) throw Error(path + " is truncated (in the header)");
    for (int k = 3; k >= 0; --k) hlen = hlen << 8 | static_cast<unsigned char>(all[8 + k]);
    start = 12;
  }
  if (all.size() - start < hlen) throw Error(path + " is truncated (in the header)");
  const std::string dict = all.substr(start, hlen);
  NpyHeader h = DictParser(dict, path).parse();
  h.data_offset = start + hlen;
  std::size_t count = 1;
  for (std::size_t d : h.shape) {
    if (d != 0 && count > (std::size_t(1) << 40) / d) throw Error(path + ": the shape " + shape_text(h.shape) + " is absurdly large");
    count *= d;
  }
  const std::size_t item = h.f32 ? 4 : 8, have = all.size() - h.data_offset;
  if (have < count * item)
    throw Error(path + " is truncated: " + std::to_string(have) + " bytes of data, the header's shape " + shape_text(h.shape) +
                " needs " + std::to_string(count * item));
  if (have > count * item)
    throw Error(path + ": " + std::to_string(have - count * item) + " bytes after the data of shape " + shape_text(h.shape) +
                " (the file is corrupt)");
  // the values in file order
  std::vector<double> file(count);
  const char* data = all.data() + h.data_offset;
  for (std::size_t i = 0; i < count; ++i) {
    if (h.f32) {
      float f;
      std::memcpy(&f, data + 4 * i, 4);
      file[i] = f;
    } else {
      std::memcpy(&file[i], data + 8 * i, 8);
    }
  }
  // a field is a measurement: one NaN or infinity makes every estimate from it meaningless
  for (std::size_t i = 0; i < count; ++i)
    if (!std::isfinite(file[i])) {
      // the numpy index a[i0, i1, ...] of the i-th value in file order
      std::vector<std::size_t> idx(h.shape.size());
      std::size_t rest = i;
      if (h.fortran)
        for (std::size_t k = 0; k < idx.size(); ++k) idx[k] = rest % h.shape[k], rest /= h.shape[k];
      else
        for (std::size_t k = idx.size(); k-- > 0;) idx[k] = rest % h.shape[k], rest /= h.shape[k];
      std::string at;
      for (std::size_t k = 0; k < idx.size(); ++k) at += (k ? ", " : "") + std::to_string(idx[k]);
      throw Error(path + ": the value at index [" + at + "] is " + (std::isnan(file[i]) ? "NaN" : "infinite") +
                  " (the first non-finite value in file order): a field with non-finite values cannot be analysed; "
                  "coarse-grain it again (greenpack cg)");
    }
  if (shape) *shape = h.shape;
  if (h.fortran || h.shape.size() < 2) return file;
  // C order (last index fastest) to first index fastest: walk the file in order with an
  // odometer over the indices, last one turning fastest
  const std::size_t nd = h.shape.size();
  std::vector<std::size_t> stride(nd, 1), idx(nd, 0);
  for (std::size_t k = 1; k < nd; ++k) stride[k] = stride[k - 1] * h.shape[k - 1];
  std::vector<double> v(count);
  std::size_t at = 0;  // the first-index-fastest position of idx
  for (std::size_t i = 0; i < count; ++i) {
    v[at] = file[i];
    for (std::size_t k = nd; k-- > 0;) {
      if (++idx[k] < h.shape[k]) {
        at += stride[k];
        break;
      }
      at -= (h.shape[k] - 1) * stride[k];
      idx[k] = 0;
    }
  }
  return v;
}

std::vector<double> read_field_npy(const std::string& path, const std::vector<std::size_t>& expected, const std::string& why) {
  std::vector<std::size_t> shape;
  std::vector<double> v = read_field_npy(path, &shape);
  if (shape != expected)
    throw Error(path + ": shape " + shape_text(shape) + " in the header, expected " + shape_text(expected) +
                (why.empty() ? "" : " (" + why + ")"));
  return v;
}

}  // namespace greenpack
