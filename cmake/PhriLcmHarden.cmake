# Run after lcm-gen (cmake -DDIR=<dir of the generated phri/*.hpp> -P PhriLcmHarden.cmake).
# lcm-gen's C++ decoders (LCM 1.4) trust the lengths inside a message: a dynamic array is
# resized to its count before the bytes are checked, and a string's length is only checked from
# above. So one small datagram with a count of 2^31 - 1 made a service allocate gigabytes (and
# be killed), and a negative count or string length threw std::length_error out of lcm.handle()
# and ended the service (found by tests/fuzz, fuzz_lcm_messages; regressions/lcm_messages/).
# This adds, in every generated decoder, the check the generator leaves out: no count may be
# negative or exceed the bytes left (every element takes at least one), no string length may be
# 0 or less (it counts the terminating NUL). A malformed message then decodes to -1, which
# lcm-cpp drops, as it does any other undecodable message.
cmake_minimum_required(VERSION 3.16)
file(GLOB headers "${DIR}/phri/*.hpp")
foreach(header ${headers})
  file(READ "${header}" text)
  string(REGEX MATCHALL "\\.resize\\(this->[A-Za-z0-9_]+\\)" resizes "${text}")
  string(REGEX REPLACE "\n( *)(this->[A-Za-z0-9_]+(\\[a[0-9]+\\])*)\\.resize\\(this->([A-Za-z0-9_]+)\\);"
         "\n\\1if (this->\\4 < 0 || this->\\4 > maxlen - pos) return -1;  /* phri: count beyond the message */\n\\1\\2.resize(this->\\4);"
         text "${text}")
  # Strings: in arrays the length is __elem_len, a plain field's is __<field>_len__.
  string(REGEX REPLACE "if\\((__[A-Za-z0-9_]+_len(__)?) > maxlen - pos\\) return -1;"
         "if(\\1 <= 0 || \\1 > maxlen - pos) return -1;  /* phri: string length */" text "${text}")
  # Every resize and every string must now be checked, or the generator's output has changed.
  string(REGEX MATCHALL "phri: count beyond the message" checked "${text}")
  list(LENGTH resizes n_resizes)
  list(LENGTH checked n_checked)
  string(REGEX MATCH "if\\(__[A-Za-z0-9_]+ > maxlen - pos\\)" unchecked_string "${text}")
  if(NOT n_resizes EQUAL n_checked OR unchecked_string)
    message(FATAL_ERROR "PhriLcmHarden: ${header}: ${n_resizes} resizes, ${n_checked} checked; lcm-gen's output changed")
  endif()
  file(WRITE "${header}" "${text}")
endforeach()
