# dupin REST API (docs/architecture.md). Written in a plain YAML subset (block mappings and
# sequences, one-line scalars, [a, b] lists) so tests/server_api_test.cpp can read it without a
# YAML library and check the running server against it: every path answers with a declared
# status, and every `required` key of the JSON answers is present.
openapi: 3.0.3
info:
  title: dupin
  version: 0.1.0
  description: "Planar hex-dominant (PHex) remeshing of freeform surfaces (Dupin meshing). Stateless: a request carries its whole mesh."
servers:
  - url: http://localhost:8080
paths:
  /v1/remesh:
    post:
      summary: Remesh a triangle mesh into a planar hex-dominant mesh
      description: "Body is a JSON request (application/json) or a raw mesh with parameters in the query string. Content-Encoding gzip is accepted; Accept-Encoding gzip compresses the answer. Accept model/obj (or model/ply, model/off, model/stl, application/octet-stream for Draco) returns the mesh alone with statistics in X-Dupin-* headers (Draco and STL hold triangles only: their n-gons are ear-clipped). Accept application/x-ndjson (or text/event-stream, the same events as SSE data: lines) answers 200 with a chunked stream of ProgressEvent objects, one a line: queued, stage start/done, progress fractions inside long stages, alive every 5 s without others, and last the result (event result, with the JSON answer's members) or the error (event error, with its HTTP status); failures known before the job starts stay plain error answers. A client that closes the stream cancels its job. include=fabrication (query or params) runs the fabrication stage and adds panels, nodes, beams, panel_types and fabrication to the JSON answer; Accept image/svg+xml or application/dxf returns the stage's cut sheets instead (docs/fabrication.md). variants=N (1 to 8, JSON and progress answers only) runs N layout alternatives, seeds variant_seed to variant_seed + N - 1: the first stays at the top level, all N are listed under variants (docs/guidance.md \"Layout alternatives\")."
      parameters:
        - name: method
          in: query
          required: false
          description: "Any parameter of GET /v1/info params (method, hex_size, target_faces, a, ..., timeout_s) may be given in the query string; fixed_vertices, size_field and size_multiplier as comma-separated lists, attractors, feature_edges and feature_polylines as JSON text (all also accepted in a JSON body). Body params override query params."
          schema:
            type: string
      requestBody:
        required: true
        content:
          application/json:
            schema:
              $ref: "#/components/schemas/RemeshRequest"
          model/obj:
            schema:
              type: string
          text/plain:
            schema:
              type: string
          model/ply:
            schema:
              type: string
              format: binary
          model/off:
            schema:
              type: string
          model/stl:
            schema:
              type: string
              format: binary
          application/octet-stream:
            schema:
              type: string
              format: binary
      responses:
        "200":
          description: "The PHex mesh with per-face planarity and type, statistics, per-stage times and warnings (or the mesh alone, see Accept)."
          headers:
            X-Dupin-Faces:
              description: number of output faces (mesh answers)
              schema:
                type: integer
            X-Dupin-Vertices:
              description: number of output vertices (mesh answers)
              schema:
                type: integer
            X-Dupin-Planarity-Max:
              description: largest face planarity in percent (mesh answers)
              schema:
                type: number
            X-Dupin-Statistics:
              description: statistics as one-line JSON (mesh answers)
              schema:
                type: string
            Server-Timing:
              description: "queue;dur=<ms waiting for a worker>, pipeline;dur=<ms in run_pipeline>"
              schema:
                type: string
            X-Dupin-Panel-Types:
              description: number of congruent panel types (cut-sheet answers)
              schema:
                type: integer
            X-Dupin-Sheets:
              description: number of cut sheets (cut-sheet answers)
              schema:
                type: integer
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/RemeshResponse"
            model/obj:
              schema:
                type: string
            application/x-ndjson:
              schema:
                $ref: "#/components/schemas/ProgressEvent"
            text/event-stream:
              schema:
                type: string
                description: "data: <ProgressEvent JSON> lines, each followed by a blank line"
            image/svg+xml:
              schema:
                type: string
            application/dxf:
              schema:
                type: string
        "400":
          $ref: "#/components/responses/Error"
        "413":
          $ref: "#/components/responses/Error"
        "405":
          description: "another method than POST (the Allow header names the allowed ones); every endpoint answers so"
        "415":
          $ref: "#/components/responses/Error"
        "422":
          $ref: "#/components/responses/Error"
        "431":
          description: "more than limits.max_headers header lines or limits.max_header_bytes of request line and headers"
        "499":
          $ref: "#/components/responses/Error"
        "500":
          $ref: "#/components/responses/Error"
        "503":
          $ref: "#/components/responses/Busy"
        "504":
          $ref: "#/components/responses/Error"
  /v1/info:
    get:
      summary: Version, every parameter with default, range and meaning, and the server's limits
      responses:
        "200":
          description: service description
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Info"
  /livez:
    get:
      summary: Liveness (the process serves HTTP)
      responses:
        "200":
          description: alive
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Status"
  /readyz:
    get:
      summary: Readiness; 503 while the worker pool and queue are full or while draining after SIGTERM
      responses:
        "200":
          description: ready
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Readiness"
        "503":
          description: saturated or draining
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Readiness"
  /metrics:
    get:
      summary: Prometheus metrics (text exposition 0.0.4)
      description: "dupin_http_requests_total{route,method,status}, dupin_http_request_duration_seconds{route}, dupin_stage_duration_seconds{stage}, dupin_queue_depth, dupin_queue_capacity, dupin_workers_busy, dupin_workers, dupin_rejected_requests_total{reason}, dupin_cancelled_jobs_total{reason}, dupin_errors_total{code}, dupin_in_flight_requests, dupin_draining."
      responses:
        "200":
          description: metrics
          content:
            text/plain:
              schema:
                type: string
  /:
    get:
      summary: Grasshopper Hops, list of components
      description: "A request that accepts text/html (a browser) is redirected (303) to /viewer/ when the viewer is served, or gets a short HTML index page naming the endpoints."
      responses:
        "200":
          description: component metadata list
          content:
            application/json:
              schema:
                type: array
                items:
                  $ref: "#/components/schemas/HopsMetadata"
  /remesh:
    get:
      summary: Grasshopper Hops, metadata of the remesh component
      responses:
        "200":
          description: component metadata
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/HopsMetadata"
    post:
      summary: Grasshopper Hops, solve the remesh component (same body as POST /solve; pointer not needed)
      requestBody:
        required: true
        content:
          application/json:
            schema:
              $ref: "#/components/schemas/HopsSolveRequest"
      responses:
        "200":
          description: "Always 200 with values, errors and warnings (errors non-empty on failure; X-Dupin-Error and X-Dupin-Status carry the REST error code and status)."
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/HopsSolveResponse"
  /solve:
    post:
      summary: Grasshopper Hops, solve dispatched on pointer (a URL or name ending in /remesh)
      requestBody:
        required: true
        content:
          application/json:
            schema:
              $ref: "#/components/schemas/HopsSolveRequest"
      responses:
        "200":
          description: "Always 200 with values, errors and warnings."
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/HopsSolveResponse"
components:
  responses:
    Error:
      description: "An error: 400 malformed input, 413 too large, 415 media type, 422 a mesh that cannot be remeshed (message names the element), 499 client closed the connection, 500 internal (message carries an id, detail is only logged), 504 time limit."
      content:
        application/json:
          schema:
            $ref: "#/components/schemas/Error"
    Busy:
      description: "Worker pool and queue are full, or the server is draining: retry after Retry-After seconds."
      headers:
        Retry-After:
          description: seconds to wait
          schema:
            type: integer
      content:
        application/json:
          schema:
            $ref: "#/components/schemas/Error"
  schemas:
    Mesh:
      type: object
      required: [vertices, faces]
      properties:
        vertices:
          type: array
          description: "#V by 3 coordinates"
          items:
            type: array
            items:
              type: number
        faces:
          type: array
          description: "#F faces, each a list of vertex indices counter-clockwise"
          items:
            type: array
            items:
              type: integer
    RemeshRequest:
      type: object
      required: [mesh]
      properties:
        mesh:
          $ref: "#/components/schemas/Mesh"
        params:
          type: object
          description: "Parameters by name as listed by GET /v1/info (unknown names are rejected with 400 naming params.<name>; a bad item of an array parameter names its index: params.size_field[3], params.attractors[1].radius). feature_edges: [[i, j], ...] input vertex index pairs that must be edges of the welded input (else 400 naming params.feature_edges[k]); feature_polylines: [[[x, y, z], ...], ...] points within 5 % of the bbox diagonal of the surface (else 400 naming params.feature_polylines[k][i]), each snapped to the nearest vertex of its closest triangle and joined to the next along the mesh edges closest to the segment between them. Both are followed like creases, with detect_features or without."
          properties:
            size_field:
              type: array
              description: "target hex diameter per input vertex, model units (> 0); with hex_size 0 its median is the global size (docs/guidance.md)"
              items:
                type: number
            size_multiplier:
              type: array
              description: "factor on the global hex size per input vertex (> 0); not with size_field"
              items:
                type: number
            attractors:
              type: array
              description: "smaller (factor < 1) or larger cells near points and polylines, 1 from radius on; several combine by attractor_combine, the result multiplies the size field's and is clamped to [0.1, 10]"
              items:
                type: object
                required: [points, radius]
                properties:
                  points:
                    type: array
                    description: "one point (a point attractor) or several (a polyline), model units"
                    items:
                      type: array
                      items:
                        type: number
                  radius:
                    type: number
                    description: "model units, > 0"
                  factor:
                    type: number
                    description: "size factor at the attractor (> 0, default 0.5)"
                  falloff:
                    type: string
                    enum: [linear, smooth]
            attractor_combine:
              type: string
              enum: [min, product]
            guide_curves:
              type: array
              description: "guide strokes [[[x, y, z], ...], ...], model units: within guide_radius (0 = 1.5 cells) of a curve the rows of cells run along it, pulled with guide_weight (or held, guide_hard); a bad point names params.guide_curves[k][i]"
              items:
                type: array
                items:
                  type: array
                  items:
                    type: number
            orientation:
              description: "direction [x, y, z] the rows follow where the curvature does not guide (planar or nearly umbilic faces), or one number: their angle in plan, degrees from +X towards +Y seen from +Z (90 = [0, 1, 0]); [0, 0, 0] = none; anything else is a 400 naming params.orientation"
              oneOf:
                - type: array
                  items:
                    type: number
                  minItems: 3
                  maxItems: 3
                - type: number
            max_panel_diameter:
              type: number
              description: "model units, 0 = off: caps the planned cell size; faces above it are reported in statistics.panel_size and warnings"
            min_panel_diameter:
              type: number
              description: "model units, 0 = off: floors the planned cell size; faces below it are reported"
            variants:
              type: integer
              description: "layout alternatives, 1 to 8 (default 1: the answer as without it); outside, or above 1 with a mesh or cut-sheet Accept, 400 naming params.variants. The N runs share timeout_s and max_output_faces (each gets max_output_faces / N) and count N times in the memory estimate"
            variant_seed:
              type: integer
              description: "seed of the first layout (default 0, the plain layout; at most 1000000000 - variants + 1): another seed moves the lattice where no singularity pins it, turns the rows where nothing guides them, turns the hexagons of elliptic parts where that adds no singularity and, where singularities pin the lattice, rounds one of its integer choices the other way"
    FaceInfo:
      type: object
      required: [planarity, planarity_before, type, curvature]
      properties:
        planarity:
          type: number
          description: paper planarity in percent after planarization
        planarity_before:
          type: number
        distance:
          type: number
          description: the face's max distance to the input surface in percent of the input's bbox diagonal (absent when compute_distance is false)
        plane_distance:
          type: number
          description: "largest distance of the face's vertices from its least-squares plane, model units (what Rhino's IsPlanar(tol) compares with tol)"
        plane_distance_relative:
          type: number
          description: plane_distance over the face's diameter
        outside_size_limits:
          type: boolean
          description: "the face's diameter is above max_panel_diameter or below min_panel_diameter (present only when one of them is set)"
        within_tolerance:
          type: boolean
          description: "plane_distance is within the flatness tolerance (planarity_tolerance, or planarity_tolerance_relative x the face's diameter); faces above it are also named in warnings"
        type:
          type: string
          enum: [hex_convex, hex_rectangular, hex_concave, pentagon, heptagon, polygon, boundary_cell]
          description: "a face with a boundary edge (shared with no other face) is a boundary_cell whatever its degree or shape; any other face is a pentagon, heptagon, other polygon or a hexagon by its shape in its best-fit plane (concave: an interior angle above 190 degrees; rectangular: two angles within 10 degrees of 180; else convex). statistics.structure.face_types counts these same types."
        curvature:
          type: string
    RemeshResponse:
      type: object
      required: [mesh, faces, features, statistics, validation, times, warnings]
      properties:
        mesh:
          $ref: "#/components/schemas/Mesh"
        faces:
          type: array
          items:
            $ref: "#/components/schemas/FaceInfo"
        statistics:
          type: object
          description: "structure, fidelity (distance in percent of the bbox diagonal) and planarity aggregates (planarity_mean/max in percent, plane_distance_max in multiples of a face's mean edge length); flatness: {tolerance, tolerance_relative, max, mean (plane distance, model units), max_relative, mean_relative (fractions of each face's diameter), faces_above_tolerance, fraction_within_tolerance, projection_iterations, exact_vertices, exact_ill_conditioned, exact_over_determined}; panel_size: {diameter: {min, p10, median, p90, max} (model units), faces_above_max, faces_below_min, above_max, below_min (face indices, at most 1000 each), size_multiplier: {min, max, clamped_vertices, limited_faces, floor}}"
          properties:
            features:
              type: object
              description: "feature curves followed: edges, chains, corners, dropped (detected edges dropped as noise), too_dense, given_edges (mesh edges named by feature_edges and the feature_polylines' chains, each once), given_polylines (polylines mapped); the curves themselves are in features.curves"
              properties:
                given_edges:
                  type: integer
                given_polylines:
                  type: integer
            boundary_cells:
              type: object
              required: [count, distinct_shapes, shape_tolerance, full_cell_from]
              description: "faces with a boundary edge against a full cell (the median interior hexagon's area; full_cell_from nominal: the lattice's cell when there is none): area_fraction {min, p10, median} (nearest rank) and below_40_percent, or a note when no full cell is known; distinct_shapes: classes of boundary cells congruent (rotation, translation, mirror image) within shape_tolerance, the flatness tolerance in model units"
              properties:
                count:
                  type: integer
                distinct_shapes:
                  type: integer
                shape_tolerance:
                  type: number
                full_cell_from:
                  type: string
                  enum: [interior_hexagons, nominal, none]
                full_cell_area:
                  type: number
                  description: model units squared
                area_fraction:
                  type: object
                  properties:
                    min:
                      type: number
                    p10:
                      type: number
                    median:
                      type: number
                below_40_percent:
                  type: integer
                note:
                  type: string
            structure:
              type: object
              properties:
                face_types:
                  type: object
                  description: "number of faces of each type (every one of hex_convex, hex_rectangular, hex_concave, pentagon, heptagon, polygon, boundary_cell, zeros included): the faces' own type values counted, so they sum to num_faces; num_interior_faces is num_faces minus boundary_cell"
                  additionalProperties:
                    type: integer
                convex_hex:
                  type: integer
                  description: face_types.hex_convex (interior hexagons only)
                rectangular_hex:
                  type: integer
                  description: face_types.hex_rectangular (interior hexagons only)
                concave_hex:
                  type: integer
                  description: face_types.hex_concave (interior hexagons only)
        features:
          type: object
          required: [curves]
          description: "the feature curves the output follows: the detected creases and the feature_edges / feature_polylines given, of every component"
          properties:
            curves:
              type: array
              description: "polylines [[[x, y, z], ...], ...] of input points, model units (a closed one repeats its first point); [] when there are none (method tpi, detect_features=false without given curves, a smooth surface)"
              items:
                type: array
                items:
                  type: array
                  items:
                    type: number
        validation:
          type: object
          required: [input_vertices, input_faces, output_vertices, output_faces, repairs]
          properties:
            input_vertices:
              type: integer
            input_faces:
              type: integer
            output_vertices:
              type: integer
            output_faces:
              type: integer
            repairs:
              type: array
              items:
                type: object
        times:
          type: object
          required: [total]
          description: seconds per stage, and total
          properties:
            total:
              type: number
        warnings:
          type: array
          items:
            type: string
        variants:
          type: array
          description: "with variants above 1, one per layout alternative in seed order, the first being the layout at the top level"
          items:
            $ref: "#/components/schemas/Variant"
        panels:
          type: array
          description: "with include=fabrication, one per face (model units, angles in degrees)"
          items:
            $ref: "#/components/schemas/Panel"
        nodes:
          type: array
          description: "with include=fabrication, one per vertex"
          items:
            $ref: "#/components/schemas/Node"
        beams:
          type: array
          description: "with include=fabrication, one per edge"
          items:
            $ref: "#/components/schemas/Beam"
        panel_types:
          type: array
          description: "with include=fabrication, congruent panels by type, in the order of their first panel"
          items:
            type: object
            required: [id, representative, count, panels]
        fabrication:
          type: object
          description: "with include=fabrication: statistics {panels, nodes, beams, edge_length_min, edge_length_median, edge_length_max, distinct_lengths, length_tolerance, panel_types, congruence_tolerance}, largest_types [{type, count, representative}], sheets {count, width, height, spacing, text_height}"
    Variant:
      type: object
      required: [seed, mesh, faces, statistics, warnings]
      properties:
        seed:
          type: integer
          description: the variant_seed this layout was made with
        mesh:
          $ref: "#/components/schemas/Mesh"
        faces:
          type: array
          items:
            $ref: "#/components/schemas/FaceInfo"
        statistics:
          type: object
          description: as the answer's statistics
        warnings:
          type: array
          items:
            type: string
    Panel:
      type: object
      required: [id, vertices, normal, offset, origin, x_axis, y_axis, outline, area, perimeter, diameter, max_plane_distance, planarity, type, inner_angles, outer_angles]
      properties:
        id:
          type: integer
          description: the face index
        vertices:
          type: array
          items:
            type: integer
        normal:
          type: array
          description: unit normal of the best-fit plane normal . x = offset
          items:
            type: number
        offset:
          type: number
        outline:
          type: array
          description: "corners in the panel's frame (origin at the area centroid, x along the longest side), counter-clockwise"
          items:
            type: array
            items:
              type: number
        area:
          type: number
        type:
          type: integer
          description: panel type id (congruent within congruence_tolerance, mirror images included)
        face_type:
          type: string
        sheet:
          type: integer
          description: "the cut sheet it is on; sheet_offset is where its frame origin sits there"
    Node:
      type: object
      required: [id, valence, boundary, normal, beams, angles]
      properties:
        valence:
          type: integer
        angles:
          type: array
          description: degrees between consecutive beams around the node axis
          items:
            type: number
    Beam:
      type: object
      required: [id, vertices, faces, length, dihedral_angle, node_axis_deviation]
      properties:
        length:
          type: number
        dihedral_angle:
          type: number
          nullable: true
          description: "degrees between the two panels on their back side (180 flat); null on a boundary edge"
        node_axis_deviation:
          type: number
          description: degrees of twist between the planes through the beam and the node axes at its ends
    Error:
      type: object
      required: [error]
      properties:
        error:
          type: object
          required: [code, message, field]
          properties:
            code:
              type: string
              enum: [invalid_input, io, too_large, unsupported_media_type, topology, solver, busy, timeout, cancelled, not_found, method_not_allowed, cors_origin_not_allowed, internal]
            message:
              type: string
            field:
              type: string
              nullable: true
              description: "the offending element or option: body, params.hex_size, vertices[3], faces[12], Content-Type"
    ProgressEvent:
      type: object
      description: "One line of the progress stream (Accept application/x-ndjson or text/event-stream)."
      required: [event]
      properties:
        event:
          type: string
          enum: [queued, stage, progress, alive, result, error]
        stage:
          type: string
          description: "stage and progress events: validate, features, curvature, metric, curvature_shape, field, param, extract, reshape, planarize, measure (tpi: validate, tpi, measure)"
        status:
          description: "stage events: start or done; error events: the HTTP status the plain answer would have had"
        seconds:
          type: number
          description: "stage done: the stage's time"
        fraction:
          type: number
          description: "progress: the fraction of the stage done, strictly between 0 and 1, never decreasing within the stage"
        workers_busy:
          type: integer
          description: "queued: workers running other jobs"
        queue_depth:
          type: integer
          description: "queued: jobs waiting"
        error:
          $ref: "#/components/schemas/Error/properties/error"
    Info:
      type: object
      required: [name, version, api, params, limits, formats, endpoints]
      properties:
        name:
          type: string
        version:
          type: string
        api:
          type: string
        params:
          type: object
          description: "name -> {type, default, min, max, choices, description}; min_exclusive / max_exclusive: true where that bound is excluded"
        limits:
          type: object
          required: [max_body_bytes, max_decompressed_bytes, max_faces, timeout_s, workers, queue]
          properties:
            max_body_bytes:
              type: integer
            max_decompressed_bytes:
              type: integer
            max_faces:
              type: integer
            timeout_s:
              type: number
            workers:
              type: integer
            queue:
              type: integer
            max_output_faces:
              type: integer
              description: "estimated output faces above which a request is refused before the parametrization (422 output_too_large naming hex_size and the smallest allowed value)"
            max_json_depth:
              type: integer
            max_json_values_outside_mesh:
              type: integer
            drain_timeout_s:
              type: number
            max_headers:
              type: integer
            max_header_bytes:
              type: integer
            max_client_connections:
              type: integer
              description: "open connections per client address; more get 503 (/livez, /readyz, /metrics exempt); 0 = no cap"
            memory_budget_bytes:
              type: integer
              description: "memory all requests together may reserve; a request whose estimate does not fit gets 503 (413 when it alone exceeds it)"
            memory_estimate:
              type: object
              description: "the reservation formula: bytes per body byte while reading and parsing, pipeline base, per input triangle and per estimated output face"
        formats:
          type: object
        endpoints:
          type: array
          items:
            type: string
    Status:
      type: object
      required: [status]
      properties:
        status:
          type: string
    Readiness:
      type: object
      required: [status, workers, workers_busy, queue_depth, queue_capacity]
      properties:
        status:
          type: string
          enum: [ready, saturated, draining]
        workers:
          type: integer
        workers_busy:
          type: integer
        queue_depth:
          type: integer
        queue_capacity:
          type: integer
    HopsParam:
      type: object
      required: [Name, Nickname, ParamType]
      properties:
        Name:
          type: string
        Nickname:
          type: string
        Description:
          type: string
        ParamType:
          type: string
          enum: [Point, Vector, Integer, Number, Boolean, Text]
        AtLeast:
          type: integer
        AtMost:
          type: integer
        Default: {}
        Minimum:
          type: number
        Maximum:
          type: number
    HopsMetadata:
      type: object
      required: [Uri, Name, Description, Inputs, Outputs]
      properties:
        Uri:
          type: string
        Name:
          type: string
        Description:
          type: string
        Inputs:
          type: array
          items:
            $ref: "#/components/schemas/HopsParam"
        Outputs:
          type: array
          items:
            $ref: "#/components/schemas/HopsParam"
    HopsItem:
      type: object
      required: [type, data]
      properties:
        type:
          type: string
          description: "System.Double, System.Int32, System.Boolean, System.String, Rhino.Geometry.Point3d"
        data:
          type: string
          description: "JSON-encoded value: \"1.5\", \"true\", a quoted string, or {\"X\":..,\"Y\":..,\"Z\":..}"
    HopsTree:
      type: object
      required: [ParamName, InnerTree]
      properties:
        ParamName:
          type: string
        InnerTree:
          type: object
          description: "path key ({0}, {0;1} or 0) -> list of HopsItem"
    HopsSolveRequest:
      type: object
      required: [values]
      properties:
        pointer:
          type: string
        values:
          type: array
          items:
            $ref: "#/components/schemas/HopsTree"
    HopsSolveResponse:
      type: object
      required: [values, errors, warnings]
      properties:
        values:
          type: array
          items:
            $ref: "#/components/schemas/HopsTree"
        errors:
          type: array
          items:
            type: string
        warnings:
          type: array
          items:
            type: string
