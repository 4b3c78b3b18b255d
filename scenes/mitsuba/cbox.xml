<!-- The Cornell box as Mitsuba 3's cbox-rgb scene sets it up: the measured geometry
     (scenes/meshes/cbox, OBJ), its RGB reflectances and light, a camera with a vertical
     field of view, and `path` with max_depth 8. Rendered alike by Mitsuba 3 and musa
     (python/tests/test_against_mitsuba.py). $spp, $width and $height may be set with -D. -->
<scene version="3.0.0">
    <default name="spp" value="64"/>
    <default name="width" value="256"/>
    <default name="height" value="256"/>
    <path value="../meshes/cbox"/>
    <integrator type="path">
        <integer name="max_depth" value="8"/>
    </integrator>
    <sensor type="perspective">
        <float name="fov" value="39.3077"/>
        <string name="fov_axis" value="y"/>
        <transform name="to_world">
            <lookat origin="278, 273, -800" target="278, 273, -799" up="0, 1, 0"/>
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
    <bsdf type="diffuse" id="white"><rgb name="reflectance" value="0.885809, 0.698859, 0.666422"/></bsdf>
    <bsdf type="diffuse" id="green"><rgb name="reflectance" value="0.105421, 0.37798, 0.076425"/></bsdf>
    <bsdf type="diffuse" id="red"><rgb name="reflectance" value="0.570068, 0.0430135, 0.0443706"/></bsdf>
    <shape type="obj">
        <string name="filename" value="cbox_luminaire.obj"/>
        <transform name="to_world"><translate y="-0.5"/></transform>
        <emitter type="area"><rgb name="radiance" value="18.387, 10.9873, 2.75357"/></emitter>
    </shape>
    <shape type="obj"><string name="filename" value="cbox_floor.obj"/><ref id="white"/></shape>
    <shape type="obj"><string name="filename" value="cbox_ceiling.obj"/><ref id="white"/></shape>
    <shape type="obj"><string name="filename" value="cbox_back.obj"/><ref id="white"/></shape>
    <shape type="obj"><string name="filename" value="cbox_greenwall.obj"/><ref id="green"/></shape>
    <shape type="obj"><string name="filename" value="cbox_redwall.obj"/><ref id="red"/></shape>
    <shape type="obj"><string name="filename" value="cbox_smallbox.obj"/><ref id="white"/></shape>
    <shape type="obj"><string name="filename" value="cbox_largebox.obj"/><ref id="white"/></shape>
</scene>
