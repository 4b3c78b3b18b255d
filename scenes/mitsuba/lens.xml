<!-- A thin lens focused on a checkered PLY torus, with an OBJ banana (its own texture) in
     front and an OBJ bowl behind, out of focus: Mitsuba 3's `thinlens` sensor, `tent`
     reconstruction filter, `obj` and `ply` shapes and a sampler chosen by $sampler
     (stratified by default). Rendered alike by Mitsuba 3 and musa
     (python/tests/test_against_mitsuba.py). $spp, $width, $height and $sampler may be set
     with -D. -->
<scene version="3.0.0">
    <default name="spp" value="64"/>
    <default name="width" value="320"/>
    <default name="height" value="240"/>
    <default name="sampler" value="stratified"/>
    <path value="../meshes"/>
    <integrator type="path">
        <integer name="max_depth" value="6"/>
    </integrator>
    <sensor type="thinlens">
        <float name="fov" value="30"/>
        <float name="aperture_radius" value="0.04"/>
        <float name="focus_distance" value="2.2"/>
        <transform name="to_world">
            <lookat origin="0, 0.9, 2" target="0, 0.15, 0" up="0, 1, 0"/>
        </transform>
        <sampler type="$sampler">
            <integer name="sample_count" value="$spp"/>
        </sampler>
        <film type="hdrfilm">
            <integer name="width" value="$width"/>
            <integer name="height" value="$height"/>
            <rfilter type="tent"/>
        </film>
    </sensor>
    <emitter type="constant">
        <rgb name="radiance" value="0.3, 0.32, 0.35"/>
    </emitter>
    <shape type="rectangle">
        <transform name="to_world"><scale value="0.8"/><rotate x="1" angle="90"/><translate x="-0.6" y="2.2" z="0.8"/></transform>
        <emitter type="area"><rgb name="radiance" value="5, 4.6, 4"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale value="4"/><rotate x="1" angle="-90"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0.45, 0.45, 0.42"/></bsdf>
    </shape>
    <shape type="ply">
        <string name="filename" value="../mitsuba/meshes/torus.ply"/>
        <transform name="to_world"><rotate x="1" angle="20"/><translate y="0.14"/></transform>
        <bsdf type="diffuse">
            <texture type="checkerboard" name="reflectance">
                <rgb name="color0" value="0.1, 0.2, 0.6"/>
                <rgb name="color1" value="0.8, 0.75, 0.3"/>
                <transform name="to_uv"><scale x="12" y="4"/><translate x="0.03" y="0.1"/></transform>
            </texture>
        </bsdf>
    </shape>
    <shape type="obj">
        <string name="filename" value="banana/textured_simple_reoriented.obj"/>
        <transform name="to_world"><scale value="3"/><rotate y="1" angle="-30"/><translate x="0.15" y="0.11" z="0.6"/></transform>
        <bsdf type="diffuse">
            <texture type="bitmap" name="reflectance">
                <string name="filename" value="banana/texture_map.png"/>
            </texture>
        </bsdf>
    </shape>
    <shape type="obj">
        <string name="filename" value="bowl/evo_bowl.obj"/>
        <transform name="to_world"><scale value="5"/><translate x="-0.6" y="0.153" z="-0.9"/></transform>
        <bsdf type="plastic"><rgb name="diffuse_reflectance" value="0.7, 0.25, 0.2"/></bsdf>
    </shape>
</scene>
