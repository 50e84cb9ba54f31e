# The DDS interface, compiled by Cyclone's idlc into C types and descriptors.
# No default-extensibility flag: every type in roadside.idl carries its own, so
# a subscriber's plain `idlc roadside.idl` makes the same types as the node's.
idlc_generate(TARGET rt_idl FILES roadside.idl)
target_link_libraries(rt_idl INTERFACE CycloneDDS::ddsc)
