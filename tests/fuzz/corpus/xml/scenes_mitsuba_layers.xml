<!-- BSDFs made of others (blendbsdf, mask, normalmap, null), a bitmap placed by to_uv, and a
     shapegroup drawn twice by instances: Mitsuba 3 XML, rendered alike by Mitsuba 3 and musa
     (python/tests/test_against_mitsuba.py). $spp, $width and $height may be set with -D. -->
<scene version="3.0.0">
    <default name="spp" value="64"/>
    <default name="width" value="320"/>
    <default name="height" value="240"/>
    <integrator type="path">
        <integer name="max_depth" value="6"/>
    </integrator>
    <sensor type="perspective">
        <float name="fov" value="40"/>
        <transform name="to_world">
            <lookat origin="0, 1.5, 3.2" target="0, 0.35, 0" up="0, 1, 0"/>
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
    <emitter type="constant"><rgb name="radiance" value="0.3, 0.3, 0.35"/></emitter>
    <shape type="rectangle">
        <transform name="to_world"><scale value="0.8"/><rotate x="1" angle="90"/><translate y="3"/></transform>
        <emitter type="area"><rgb name="radiance" value="6, 6, 6"/></emitter>
    </shape>
    <!-- The floor: bricks, their image turned and repeated twice by to_uv. -->
    <shape type="rectangle">
        <transform name="to_world"><scale value="3"/><rotate x="1" angle="-90"/></transform>
        <bsdf type="diffuse">
            <texture type="bitmap" name="reflectance">
                <string name="filename" value="../textures/Bricks075B_1K-PNG_Color.png"/>
                <transform name="to_uv"><scale x="2" y="2"/><rotate z="1" angle="30"/></transform>
            </texture>
        </bsdf>
    </shape>
    <!-- A group of a sphere and a cube, twice. -->
    <shape type="shapegroup" id="pair">
        <shape type="sphere">
            <point name="center" x="0" y="0.3" z="0"/>
            <float name="radius" value="0.3"/>
            <bsdf type="blendbsdf">
                <float name="weight" value="0.3"/>
                <bsdf type="diffuse"><rgb name="reflectance" value="0.8, 0.2, 0.1"/></bsdf>
                <bsdf type="roughconductor"><string name="material" value="Au"/><float name="alpha" value="0.1"/></bsdf>
            </bsdf>
        </shape>
        <shape type="cube">
            <transform name="to_world"><scale value="0.15"/><translate x="0.5" y="0.15" z="0.1"/></transform>
            <bsdf type="normalmap">
                <texture type="bitmap" name="normalmap">
                    <string name="filename" value="../textures/Bricks075B_1K-PNG_NormalGL.png"/>
                    <boolean name="raw" value="true"/>
                </texture>
                <bsdf type="roughplastic"><rgb name="diffuse_reflectance" value="0.2, 0.5, 0.8"/></bsdf>
            </bsdf>
        </shape>
    </shape>
    <shape type="instance">
        <ref id="pair"/>
        <transform name="to_world"><translate x="-0.8" z="-0.2"/></transform>
    </shape>
    <shape type="instance">
        <ref id="pair"/>
        <transform name="to_world"><rotate y="1" angle="-40"/><translate x="0.4" z="0.3"/></transform>
    </shape>
    <!-- A half-opaque pane, and a pane of nothing (null) in front of the light. -->
    <shape type="rectangle">
        <transform name="to_world"><scale x="0.4" y="0.3"/><translate x="0.9" y="0.5" z="-0.6"/></transform>
        <bsdf type="mask">
            <float name="opacity" value="0.5"/>
            <bsdf type="diffuse"><rgb name="reflectance" value="0.9, 0.9, 0.2"/></bsdf>
        </bsdf>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale value="1"/><rotate x="1" angle="90"/><translate y="2.5"/></transform>
        <bsdf type="null"/>
    </shape>
</scene>
