<!-- An environment map (turned and scaled), a directional and a spot emitter over a few
     shapes: Mitsuba 3 XML, rendered alike by Mitsuba 3 and musa (python/tests/test_against_mitsuba.py).
     $spp, $width and $height may be set with -D. -->
<scene version="3.0.0">
    <default name="spp" value="64"/>
    <default name="width" value="320"/>
    <default name="height" value="240"/>
    <integrator type="path">
        <integer name="max_depth" value="6"/>
    </integrator>
    <sensor type="perspective">
        <float name="fov" value="45"/>
        <transform name="to_world">
            <lookat origin="0, 1.2, 3" target="0, 0.3, 0" up="0, 1, 0"/>
        </transform>
        <sampler type="independent">
            <integer name="sample_count" value="$spp"/>
        </sampler>
        <film type="hdrfilm">
            <integer name="width" value="$width"/>
            <integer name="height" value="$height"/>
            <rfilter type="box"/>
        </film>
    </sensor>
    <emitter type="envmap">
        <string name="filename" value="../envmaps/chinese_garden_1k.hdr"/>
        <float name="scale" value="0.5"/>
        <transform name="to_world"><rotate y="1" angle="60"/></transform>
    </emitter>
    <emitter type="directional">
        <vector name="direction" x="-1" y="-2" z="-0.5"/>
        <rgb name="irradiance" value="1.5, 1.4, 1.2"/>
    </emitter>
    <emitter type="spot">
        <rgb name="intensity" value="8, 6, 4"/>
        <float name="cutoff_angle" value="25"/>
        <float name="beam_width" value="15"/>
        <transform name="to_world"><lookat origin="0.8, 2.5, 0.5" target="0.2, 0, 0" up="0, 1, 0"/></transform>
    </emitter>
    <shape type="rectangle">
        <transform name="to_world"><scale value="3"/><rotate x="1" angle="-90"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0.6, 0.6, 0.6"/></bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" x="-0.5" y="0.4" z="0"/>
        <float name="radius" value="0.4"/>
        <bsdf type="roughconductor"><string name="material" value="Al"/><float name="alpha" value="0.15"/></bsdf>
    </shape>
    <shape type="cube">
        <transform name="to_world"><scale value="0.25"/><rotate y="1" angle="20"/><translate x="0.5" y="0.25" z="0.2"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0.8, 0.3, 0.2"/></bsdf>
    </shape>
</scene>
