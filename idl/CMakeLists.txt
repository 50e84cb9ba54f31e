# The DDS interface, compiled by Cyclone's idlc into C types and descriptors.
idlc_generate(TARGET rt_idl FILES roadside.idl DEFAULT_EXTENSIBILITY appendable)
target_link_libraries(rt_idl INTERFACE CycloneDDS::ddsc)
