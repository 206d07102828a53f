<?xml version="1.0" encoding="utf-8"?>
<!-- Includes from nested directories, <path>, <default> seen by included files. -->
<scene version="3.0.0">
    <default name="r" value="0.25"/>
    <path value="../meshes"/>
    <include filename="parts/materials.xml"/>
    <include filename="parts/geometry.xml"/>
    <sensor type="perspective">
        <ref name="medium" id="water"/>
    </sensor>
</scene>
