# Run after a GoogleTest executable is linked (cmake -P): lists its tests and writes a ctest
# file with one test per suite (per parameter of a parameterised suite), run as one process.
# A process per test spent most of a short test's time starting: the dynamic loader binds
# OpenCV's and PCL's shared libraries (a quarter second, half a second under ASan) for a
# test that takes milliseconds. The names are what `ctest -R` selects:
#   FileIo, BundledMaps/AgainstBgl/"mine_b", Maps/MovingAiBenchmark/"arena.map".
# Inputs: EXE, OUT, LABELS, TIMEOUT, WORKDIR.
execute_process(COMMAND "${EXE}" --gtest_list_tests OUTPUT_VARIABLE listing RESULT_VARIABLE rc
                ERROR_VARIABLE err TIMEOUT 120)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${EXE} --gtest_list_tests failed (${rc}): ${err}")
endif()
string(REPLACE ";" "\\;" listing "${listing}")
string(REPLACE "\n" ";" lines "${listing}")
set(suite "")
set(groups "")
foreach(line IN LISTS lines)
  if(line MATCHES "^([^ #][^ ]*)\\.")
    set(suite "${CMAKE_MATCH_1}")
  elseif(line MATCHES "^  ([^ ]+)(  # GetParam\\(\\) = (.*))?$")
    set(test "${CMAKE_MATCH_1}")
    set(value "${CMAKE_MATCH_3}")
    if(test MATCHES "/([^/]+)$")
      # A parameterised test: its instance for one value is a group of its own.
      set(suffix "${CMAKE_MATCH_1}")
      if(value STREQUAL "")
        set(value "${suffix}")
      endif()
      set(name "${suite}/${value}")
      set(filter "${suite}.*/${suffix}")
    else()
      set(name "${suite}")
      set(filter "${suite}.*")
    endif()
    string(MD5 key "${name}")
    if(NOT DEFINED group_${key})
      set(group_${key} "${name}")
      set(filter_${key} "${filter}")
      list(APPEND groups ${key})
    endif()
  endif()
endforeach()
set(script "")
foreach(key IN LISTS groups)
  string(APPEND script
    "add_test([=[${group_${key}}]=] [==[${EXE}]==] [==[--gtest_filter=${filter_${key}}]==])\n"
    "set_tests_properties([=[${group_${key}}]=] PROPERTIES LABELS [==[${LABELS}]==] TIMEOUT ${TIMEOUT}"
    " WORKING_DIRECTORY [==[${WORKDIR}]==])\n")
endforeach()
file(WRITE "${OUT}" "${script}")
