// A SQLite VFS that behaves like the default one until told the disk is full: then every write answers
// SQLITE_FULL, as the unix VFS does when write() fails with ENOSPC. Registered as the default VFS for the
// life of a FullDiskVfs, so that a store opened meanwhile writes through it.
// Thread-safety: full() may be toggled from any thread while connections write.
#pragma once
#include <sqlite3.h>

#include <atomic>
#include <stdexcept>

namespace st::testing {

class FullDiskVfs {
 public:
  FullDiskVfs() {
    real_ = sqlite3_vfs_find("unix");
    if (!real_) throw std::runtime_error("no unix VFS");
    vfs_ = *real_;
    vfs_.zName = "st-full-disk";
    vfs_.pAppData = this;
    vfs_.xOpen = &Open;
    Instance() = this;
    sqlite3_vfs_register(&vfs_, /*makeDflt=*/1);
  }
  ~FullDiskVfs() {
    sqlite3_vfs_unregister(&vfs_);
    sqlite3_vfs_register(real_, 1);
    Instance() = nullptr;
  }
  FullDiskVfs(const FullDiskVfs&) = delete;
  FullDiskVfs& operator=(const FullDiskVfs&) = delete;

  void set_full(bool full) { full_ = full; }
  long refused_writes() const { return refused_; }

 private:
  static FullDiskVfs*& Instance() {
    static FullDiskVfs* instance = nullptr;
    return instance;
  }
  // The unix VFS gives each kind of file (database, WAL) a methods table of its own: each is copied
  // once with xWrite swapped, and a write finds its real table through the copy its file points at.
  static constexpr int kSlots = 8;
  struct Slot {
    const sqlite3_io_methods* real = nullptr;
    sqlite3_io_methods copy{};
  };
  static int Open(sqlite3_vfs* vfs, const char* name, sqlite3_file* file, int flags, int* out_flags) {
    auto* self = static_cast<FullDiskVfs*>(vfs->pAppData);
    const int rc = self->real_->xOpen(self->real_, name, file, flags, out_flags);
    if (rc != SQLITE_OK || !file->pMethods) return rc;
    for (Slot& slot : self->slots_) {
      if (!slot.real) {
        slot.real = file->pMethods;
        slot.copy = *file->pMethods;
        slot.copy.xWrite = &Write;
      }
      if (slot.real == file->pMethods) {
        file->pMethods = &slot.copy;
        break;
      }
    }
    return rc;
  }
  static int Write(sqlite3_file* file, const void* data, int amount, sqlite3_int64 offset) {
    FullDiskVfs* self = Instance();
    if (self->full_) {
      ++self->refused_;
      return SQLITE_FULL;
    }
    for (const Slot& slot : self->slots_)
      if (&slot.copy == file->pMethods) return slot.real->xWrite(file, data, amount, offset);
    return SQLITE_IOERR_WRITE;
  }

  sqlite3_vfs* real_ = nullptr;
  sqlite3_vfs vfs_{};
  Slot slots_[kSlots];
  std::atomic<bool> full_{false};
  std::atomic<long> refused_{0};
};

}  // namespace st::testing
