"""Exchange: a built shot out to the formats other tools read (FBX, GLB, BVH, USDZ).

One module per format or job: ``rig`` (characters, frames, names, units and axes shared
by every format), ``bvh`` (our BVH writer), ``stage`` (the flat USD an exporter reads),
``usdz`` (usd-core packaging and validation), ``blender`` + ``blender_job`` (Blender's
FBX/glTF exporters and importers, in Blender's own Python), ``gltf`` (the Khronos
validator), ``export`` (the command) and ``verify`` (round trips through third-party
readers). USD stays the source of truth; nothing here writes into the shot.
"""
