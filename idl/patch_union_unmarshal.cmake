# omniidl 4.2's unmarshalling of a union (operator<<= of each IDL union in
# the generated *SK.cc) reads its member into a new object and marks the
# union as holding it only afterwards:
#     _pd_whole = new Segmentation;
#     (*_pd_whole) <<= _n;      // MARSHAL here ...
#     ...
#   _pd__initialised = 1;       // ... and this never runs
# so a member cut short on the wire was never deleted, with everything read
# of it: up to a message (32 MiB) leaked a request (issue 23; the fuzzer
# found it, HostileInput.AUnionMemberCutShortOnTheWireLeaksNothing). This
# marks the union as holding its member as soon as it is allocated, so the
# union's destructor deletes it whatever happens next.
#   cmake -DFILE=friend_visionSK.cc -P patch_union_unmarshal.cmake
file(READ "${FILE}" code)
string(REGEX MATCHALL "_pd_[A-Za-z0-9_]+ = new [A-Za-z0-9_:]+;" allocations "${code}")
list(LENGTH allocations count)
if(count EQUAL 0)
  message(FATAL_ERROR "${FILE}: no union member allocation found: omniidl's union code changed, check the leak this script mends")
endif()
string(REGEX REPLACE "(_pd_[A-Za-z0-9_]+ = new [A-Za-z0-9_:]+;)"
       "\\1 _pd__initialised = 1;  /* friend-vision: idl/patch_union_unmarshal.cmake */" code "${code}")
file(WRITE "${FILE}" "${code}")
