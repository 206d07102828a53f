<?xml version="1.0" encoding="utf-8"?>
<!-- The Stanford bunny (28k triangles, smooth vertex normals from the OBJ) on a
     two-sided diffuse plane, lit by a rectangle area light with a plain <float>
     radiance (in Mitsuba: D65 scaled so the film sees (r,g,b) = (v,v,v)) and a
     constant environment with an <rgb> radiance (upsampled colour x D65).
     The bunny's reflectance is a wavelength:value list (linear interpolation).
     path integrator, max_depth 6, rr_depth 3; box reconstruction filter; fov on the y axis. -->
<scene version="3.0.0">
    <default name="spp" value="64"/>
    <default name="seed" value="0"/>
    <default name="res" value="256"/>

    <integrator type="path">
        <integer name="max_depth" value="6"/>
        <integer name="rr_depth" value="3"/>
    </integrator>

    <sensor type="perspective">
        <float name="fov" value="30"/>
        <string name="fov_axis" value="y"/>
        <transform name="to_world">
            <lookat origin="0.4, 1.9, 4.6" target="0, 0.7, 0" up="0, 1, 0"/>
        </transform>
        <sampler type="independent">
            <integer name="sample_count" value="$spp"/>
            <integer name="seed" value="$seed"/>
        </sampler>
        <film type="hdrfilm">
            <integer name="width" value="$res"/>
            <integer name="height" value="$res"/>
            <rfilter type="box"/>
        </film>
    </sensor>

    <shape type="obj">
        <string name="filename" value="../../examples/meshes/stanford-bunny.obj"/>
        <transform name="to_world">
            <scale value="10"/>
            <translate value="0.17, -0.333, 0"/>
        </transform>
        <bsdf type="diffuse">
            <spectrum name="reflectance" value="360:0.3, 450:0.35, 520:0.6, 600:0.8, 700:0.75, 830:0.7"/>
        </bsdf>
    </shape>

    <!-- ground plane, 8 x 8, normal +Y, two-sided -->
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="4"/>
            <rotate x="1" angle="-90"/>
        </transform>
        <bsdf type="twosided">
            <bsdf type="diffuse">
                <float name="reflectance" value="0.5"/>
            </bsdf>
        </bsdf>
    </shape>

    <!-- area light above and to the side, facing down -->
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.6"/>
            <rotate x="1" angle="90"/>
            <translate value="1.2, 3.2, 0.8"/>
        </transform>
        <emitter type="area">
            <float name="radiance" value="15"/>
        </emitter>
    </shape>

    <emitter type="constant">
        <rgb name="radiance" value="0.25, 0.3, 0.4"/>
    </emitter>
</scene>
