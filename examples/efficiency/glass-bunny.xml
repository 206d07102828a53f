<?xml version="1.0" encoding="utf-8"?>
<!-- The lecture's efficiency study: a glass (BK7) bunny over a flatly coloured background (the lecture, slide 8: 1 spp, splitting on 5 or 10 bounces without RR vs RR without splitting).
     Run: turbid efficiency examples/efficiency/glass-bunny.xml with the variants in docs/efficiency.md. -->
<scene version="3.0.0">
    <default name="spp" value="10"/>
    <default name="res" value="256"/>
    <integrator type="whitted">
        <integer name="max_depth" value="11"/><integer name="split_depth" value="0"/><boolean name="rr" value="true"/>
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
        <bsdf type="dielectric"><string name="int_ior" value="bk7"/><string name="ext_ior" value="air"/></bsdf>
    </shape>
    <emitter type="constant">
        <rgb name="radiance" value="0.9, 0.55, 0.2"/>
    </emitter>
</scene>
