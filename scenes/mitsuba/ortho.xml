<!-- An orthographic camera (its extent set by to_world's scale) looking down at shapes lit by
     a constant environment: Mitsuba 3 XML, rendered alike by Mitsuba 3 and musa
     (python/tests/test_against_mitsuba.py). $spp, $width and $height may be set with -D. -->
<scene version="3.0.0">
    <default name="spp" value="64"/>
    <default name="width" value="320"/>
    <default name="height" value="240"/>
    <integrator type="path">
        <integer name="max_depth" value="4"/>
    </integrator>
    <sensor type="orthographic">
        <transform name="to_world">
            <scale x="1.3" y="1.3"/>
            <lookat origin="1, 2, 2" target="0, 0.2, 0" up="0, 1, 0"/>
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
    <emitter type="constant"><rgb name="radiance" value="0.8, 0.9, 1.0"/></emitter>
    <shape type="rectangle">
        <transform name="to_world"><scale value="3"/><rotate x="1" angle="-90"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0.5, 0.5, 0.5"/></bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" x="-0.3" y="0.35" z="0.1"/>
        <float name="radius" value="0.35"/>
        <bsdf type="diffuse"><rgb name="reflectance" value="0.2, 0.6, 0.3"/></bsdf>
    </shape>
    <shape type="cube">
        <transform name="to_world"><scale value="0.2"/><translate x="0.5" y="0.2" z="-0.3"/></transform>
        <bsdf type="roughplastic"><rgb name="diffuse_reflectance" value="0.7, 0.2, 0.2"/></bsdf>
    </shape>
</scene>
