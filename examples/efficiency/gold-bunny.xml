<?xml version="1.0" encoding="utf-8"?>
<!-- The lecture's efficiency study: a golden (Au) bunny in front of a flatly coloured background (the lecture, slide 8: 10 spp, RR without splitting vs splitting on 1 or 2 reflections).
     Run: turbid efficiency examples/efficiency/gold-bunny.xml with the variants in docs/efficiency.md. -->
<scene version="3.0.0">
    <default name="spp" value="10"/>
    <default name="res" value="256"/>
    <integrator type="whitted">
        <integer name="max_depth" value="10"/><integer name="split_depth" value="0"/><boolean name="rr" value="true"/>
    </integrator>
    <sensor type="perspective">
        <float name="fov" value="30"/>
        <transform name="to_world">
            <lookat origin="0.0, 0.22, 0.75" target="-0.015, 0.1, 0" up="0, 1, 0"/>
        </transform>
        <sampler type="independent">
            <integer name="sample_count" value="$spp"/>
        </sampler>
        <film type="hdrfilm">
            <integer name="width" value="$res"/>
            <integer name="height" value="$res"/>
        </film>
    </sensor>
    <shape type="obj">
        <string name="filename" value="../meshes/stanford-bunny.obj"/>
        <bsdf type="conductor"><string name="material" value="Au"/></bsdf>
    </shape>
    <emitter type="constant">
        <rgb name="radiance" value="0.35, 0.45, 0.6"/>
    </emitter>
</scene>
