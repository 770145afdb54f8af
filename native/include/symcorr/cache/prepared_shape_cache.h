#pragma once
/// \file prepared_shape_cache.h
/// \brief A directory of prepared shapes on disk, so that a shape is prepared once for every
/// pair, run and process it takes part in (batch runs over a character library).
/// \ingroup cache
///
/// An entry is one file `<mesh hash>-<preparation hash>.symprep`:
/// - the *mesh hash* covers the vertex coordinates and the faces as read (so the same mesh in OFF
///   and in OBJ shares its entries, and a moved vertex does not);
/// - the *preparation hash* covers every option of `PrepareOptions` that changes the result, the
///   skeleton given instead of an extracted one (if any), and the format version.
///
/// The file starts with a magic string, the format version, the library version and the full key,
/// then the payload (every field of `PreparedShape`, in binary, doubles bit for bit) and a 64-bit
/// checksum of it. Reading checks all of these: an entry of another format, of other input or
/// options, a truncated or corrupted file is reported (`CacheLookup::message`) and never misread;
/// `PreparedShapeCache::prepare` then prepares the shape again and replaces the entry. Writers go
/// through a temporary file and a rename (io/atomic_file.h), so concurrent processes sharing one
/// directory never see half an entry; two that prepare the same shape write the same bytes.
///
/// A shape read back matches exactly as the shape that was written (same matches, same scores).

#include <optional>
#include <string>

#include "symcorr/pipeline/prepare_shape.h"
#include "symcorr/prepared/prepared_shape.h"

namespace symcorr {

/// Version of the entry format; entries of another version are ignored (and replaced).
constexpr int kPreparedShapeFormatVersion = 3;

/// \brief Key of a prepared shape: "<mesh hash>-<preparation hash>", 16 hex digits each.
/// `given_skeleton` is the skeleton used instead of an extracted one (null: extracted).
std::string prepared_shape_key(const TriangleMesh& mesh, const PrepareOptions& options,
                               const Skeleton* given_skeleton = nullptr);

/// \brief The second half of the key: hash of the options' fingerprint, the given skeleton (if
/// any) and the format version.
std::string preparation_hash(const PrepareOptions& options, const Skeleton* given_skeleton = nullptr);

/// \brief Text listing every option of `options` that changes a prepared shape, one `name=value`
/// per line with values printed exactly (the preparation hash is taken over it; the progress
/// callback is not part of it).
std::string prepare_options_fingerprint(const PrepareOptions& options);

/// \brief The bytes of an entry: header, payload and checksum (see the file comment).
std::string serialize_prepared_shape(const PreparedShape& shape, const std::string& key);

/// Outcome of reading an entry.
struct CacheLookup {
  std::optional<PreparedShape> shape;  ///< the shape, when the entry was present and valid
  bool present = false;                ///< a file was there (valid or not)
  std::string message;                 ///< why a present entry was not used (empty otherwise)
};

/// \brief Parse entry bytes; `expected_key` must equal the key stored in them. Never throws on bad
/// bytes: they give a lookup without a shape and a message.
CacheLookup deserialize_prepared_shape(const std::string& bytes, const std::string& expected_key);

/// \brief A cache directory (created when missing).
class PreparedShapeCache {
 public:
  /// \throw IOError when `directory` cannot be created or is not a directory.
  explicit PreparedShapeCache(std::string directory);

  const std::string& directory() const { return directory_; }
  /// File of the entry with `key`.
  std::string path_for(const std::string& key) const;

  /// \brief Read the entry with `key` (see `CacheLookup`). Never throws on a bad entry.
  CacheLookup read(const std::string& key) const;
  /// \brief Write (or replace) the entry with `key`, atomically. \throw IOError on write failure.
  void write(const std::string& key, const PreparedShape& shape) const;

  /// \brief `prepare` for a mesh file. The cache also remembers which key a file had (by its
  /// real path, size and modification time, in `DIR/files/`), so a file seen before is not even
  /// read: only its entry is. A file that changed is read and hashed again. The shape's name is
  /// `name`, or the path when empty. \throw what `read_mesh` and `prepare` throw.
  PreparedShape prepare_file(const std::string& path, const PrepareOptions& options, const Skeleton* given_skeleton,
                             const std::string& name = "", bool* from_cache = nullptr,
                             std::string* note = nullptr) const;

  /// \brief The prepared shape of `mesh`: read from the cache when a valid entry exists, otherwise
  /// `prepare_shape(mesh, options, given_skeleton, name)` and stored. `from_cache` (optional) says
  /// which; `note` (optional) receives why an existing entry was not used. The shape's name is
  /// `name` in both cases, and its timings hold "cache_read" (or the preparation's stages).
  /// \throw what `prepare_shape` throws; IOError when the entry cannot be written.
  PreparedShape prepare(const TriangleMesh& mesh, const PrepareOptions& options, const Skeleton* given_skeleton,
                        const std::string& name, bool* from_cache = nullptr, std::string* note = nullptr) const;

 private:
  std::string directory_;
};

}  // namespace symcorr
