// Every path a command reads or writes, checked before the work: inputs are readable regular
// files; outputs go to a writable folder, are not folders, and are distinct, as files, from
// every input and every other output.
#pragma once

#include <string>
#include <vector>

namespace pmbc::io {

//! A path named on the command line (or in a file): the flag or key that named it, used in
//! messages, and the path. An empty path is an option not given and is skipped.
struct NamedPath {
  std::string flag;
  std::string path;
};

//! Checks that `input.path` names a regular file this process can read. Throws InputError
//! naming the flag and the path: missing, a folder, not a regular file (a FIFO, a device, a
//! socket), or unreadable.
void CheckInputFile(const NamedPath& input);

//! Checks that `output.path` can be written as a file: it is not a folder, its folder
//! exists and is writable, and an existing file there is writable. A device or FIFO that
//! exists (/dev/null, /dev/stdout) is accepted: it is written in place. Throws InputError
//! naming the flag and the path.
void CheckOutputFile(const NamedPath& output);

//! True when `path` is written in place rather than through a temporary and a rename: a
//! device, a FIFO or a socket, or a path that is or leads (through symlinks) into /dev/ or
//! /proc/ (/dev/stdout, /dev/fd/1, /proc/self/fd/1: renaming over them would replace the
//! link, not write the file standard output goes to).
[[nodiscard]] bool WrittenInPlace(const std::string& path);

//! Checks that `folder.path` is a folder this process can write files in, or that it does
//! not exist and its parent is such a folder (it will be created). Throws InputError.
void CheckOutputFolder(const NamedPath& folder);

//! True when `a` and `b` name the same file: the same device and inode when both exist,
//! else the same absolute path with symlinks and `..` resolved.
[[nodiscard]] bool SameFile(const std::string& a, const std::string& b);

//! The checks of a command, before its work: every input (CheckInputFile), every output
//! (CheckOutputFile), every output distinct from every input and from every other output
//! (SameFile; devices are exempt). Empty paths are skipped. Throws InputError naming both
//! flags and paths of a clash, e.g. "--out 'a.csv' is the same file as --in 'a.csv'".
void CheckPaths(const std::vector<NamedPath>& inputs, const std::vector<NamedPath>& outputs);

}  // namespace pmbc::io
