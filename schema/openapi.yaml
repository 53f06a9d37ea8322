# schema/openapi.yaml: every route of smart-trocar serve with its roles (x-roles) and response schemas.
# Written in the JSON subset of YAML: the server and tests/server/openapi_test.cpp read it with a JSON
# parser after these comment lines. Generated from the route table by hand-kept data; edit with care.
{
 "openapi": "3.0.3",
 "info": {
  "title": "Smart-Trocar API",
  "version": "1.0.0",
  "description": "HTTP/JSON API of smart-trocar serve (DESIGN.md, 'HTTP API'). Written in the JSON subset of YAML so that the server and its tests read it with a JSON parser. x-roles lists the roles a route admits; any other role gets 403, no token 401."
 },
 "servers": [
  {
   "url": "http://127.0.0.1:8080"
  }
 ],
 "components": {
  "securitySchemes": {
   "bearer": {
    "type": "http",
    "scheme": "bearer"
   }
  },
  "schemas": {
   "Error": {
    "type": "object",
    "required": [
     "error"
    ],
    "properties": {
     "error": {
      "type": "object",
      "required": [
       "code",
       "message"
      ],
      "properties": {
       "code": {
        "type": "string"
       },
       "message": {
        "type": "string"
       },
       "field": {
        "type": "string"
       }
      }
     }
    }
   },
   "Room": {
    "type": "object",
    "required": [
     "id",
     "name",
     "created_at"
    ],
    "properties": {
     "id": {
      "type": "integer"
     },
     "name": {
      "type": "string"
     },
     "created_at": {
      "type": "string"
     }
    }
   },
   "Port": {
    "type": "object",
    "required": [
     "id",
     "room",
     "name",
     "rig"
    ],
    "properties": {
     "id": {
      "type": "integer"
     },
     "room": {
      "type": "integer"
     },
     "name": {
      "type": "string"
     },
     "rig": {
      "type": "object"
     }
    }
   },
   "Instrument": {
    "type": "object",
    "required": [
     "id",
     "code",
     "name",
     "type",
     "marker_radius_mm",
     "marker_to_tip_mm",
     "shaft_diameter_mm"
    ],
    "properties": {
     "id": {
      "type": "integer"
     },
     "code": {
      "type": "string"
     },
     "name": {
      "type": "string"
     },
     "type": {
      "type": "string"
     },
     "marker_radius_mm": {
      "type": "number"
     },
     "marker_to_tip_mm": {
      "type": "number"
     },
     "shaft_diameter_mm": {
      "type": "number"
     }
    }
   },
   "ProcedureType": {
    "type": "object",
    "required": [
     "id",
     "name",
     "expected_duration_s"
    ],
    "properties": {
     "id": {
      "type": "integer"
     },
     "name": {
      "type": "string"
     },
     "expected_duration_s": {
      "type": "number"
     }
    }
   },
   "Trainee": {
    "type": "object",
    "required": [
     "id",
     "name",
     "level"
    ],
    "properties": {
     "id": {
      "type": "integer"
     },
     "name": {
      "type": "string"
     },
     "level": {
      "type": "string",
      "enum": [
       "novice",
       "intermediate",
       "expert"
      ]
     }
    }
   },
   "Session": {
    "type": "object",
    "required": [
     "id",
     "kind",
     "room",
     "procedure_type",
     "task",
     "trainee",
     "state",
     "created_at",
     "started_at",
     "stopped_at"
    ],
    "properties": {
     "id": {
      "type": "integer"
     },
     "kind": {
      "type": "string",
      "enum": [
       "procedure",
       "training"
      ]
     },
     "room": {
      "type": "integer"
     },
     "procedure_type": {
      "type": "integer",
      "nullable": true
     },
     "task": {
      "type": "string",
      "nullable": true
     },
     "trainee": {
      "type": "integer",
      "nullable": true
     },
     "state": {
      "type": "string",
      "enum": [
       "created",
       "running",
       "stopped"
      ]
     },
     "created_at": {
      "type": "string"
     },
     "started_at": {
      "type": "string",
      "nullable": true
     },
     "stopped_at": {
      "type": "string",
      "nullable": true
     }
    }
   },
   "Event": {
    "type": "object",
    "required": [
     "id",
     "t_s",
     "port",
     "kind",
     "code",
     "detail"
    ],
    "properties": {
     "id": {
      "type": "integer"
     },
     "t_s": {
      "type": "number"
     },
     "port": {
      "type": "string"
     },
     "kind": {
      "type": "string"
     },
     "code": {
      "type": "string"
     },
     "detail": {
      "type": "object"
     }
    }
   },
   "Alert": {
    "type": "object",
    "required": [
     "id",
     "t_s",
     "port",
     "rule",
     "value",
     "detail"
    ],
    "properties": {
     "id": {
      "type": "integer"
     },
     "t_s": {
      "type": "number"
     },
     "port": {
      "type": "string"
     },
     "rule": {
      "type": "string"
     },
     "value": {
      "type": "number",
      "nullable": true
     },
     "detail": {
      "type": "object"
     }
    }
   },
   "Token": {
    "type": "object",
    "required": [
     "id",
     "role",
     "trainee",
     "label",
     "created_at",
     "revoked_at"
    ],
    "properties": {
     "id": {
      "type": "integer"
     },
     "role": {
      "type": "string"
     },
     "trainee": {
      "type": "integer",
      "nullable": true
     },
     "label": {
      "type": "string"
     },
     "created_at": {
      "type": "string"
     },
     "revoked_at": {
      "type": "string",
      "nullable": true
     }
    }
   },
   "AuditEntry": {
    "type": "object",
    "required": [
     "id",
     "at",
     "token",
     "role",
     "action",
     "target",
     "status"
    ],
    "properties": {
     "id": {
      "type": "integer"
     },
     "at": {
      "type": "string"
     },
     "token": {
      "type": "integer",
      "nullable": true
     },
     "role": {
      "type": "string"
     },
     "action": {
      "type": "string"
     },
     "target": {
      "type": "string"
     },
     "status": {
      "type": "integer"
     }
    }
   },
   "Job": {
    "type": "object",
    "required": [
     "id",
     "kind",
     "state",
     "progress",
     "session",
     "detail",
     "error",
     "created_at",
     "updated_at"
    ],
    "properties": {
     "id": {
      "type": "integer"
     },
     "kind": {
      "type": "string"
     },
     "state": {
      "type": "string",
      "enum": [
       "queued",
       "running",
       "done",
       "failed"
      ]
     },
     "progress": {
      "type": "number"
     },
     "session": {
      "type": "integer",
      "nullable": true
     },
     "detail": {
      "type": "object"
     },
     "error": {
      "type": "string"
     },
     "created_at": {
      "type": "string"
     },
     "updated_at": {
      "type": "string"
     }
    }
   },
   "LiveStatus": {
    "type": "object",
    "required": [
     "phase",
     "t_s",
     "predicted_end_s",
     "ports"
    ],
    "properties": {
     "phase": {
      "type": "string"
     },
     "t_s": {
      "type": "number"
     },
     "predicted_end_s": {
      "type": "number",
      "nullable": true
     },
     "ports": {
      "type": "object"
     },
     "alerts": {
      "type": "integer"
     }
    }
   },
   "Events": {
    "type": "object",
    "required": [
     "session",
     "events",
     "alerts"
    ],
    "properties": {
     "session": {
      "type": "integer"
     },
     "events": {
      "type": "array",
      "items": {
       "$ref": "#/components/schemas/Event"
      }
     },
     "alerts": {
      "type": "array",
      "items": {
       "$ref": "#/components/schemas/Alert"
      }
     }
    }
   },
   "Timeline": {
    "type": "object",
    "required": [
     "session",
     "live",
     "timeline",
     "status"
    ],
    "properties": {
     "session": {
      "type": "integer"
     },
     "live": {
      "type": "boolean"
     },
     "timeline": {
      "type": "object"
     },
     "status": {
      "$ref": "#/components/schemas/LiveStatus",
      "nullable": true
     }
    }
   },
   "Board": {
    "type": "object",
    "required": [
     "rooms",
     "at",
     "demo"
    ],
    "properties": {
     "at": {
      "type": "string"
     },
     "demo": {
      "type": "boolean",
      "description": "true when the rooms are simulated (serve --demo)"
     },
     "rooms": {
      "type": "array",
      "items": {
       "type": "object",
       "required": [
        "id",
        "name",
        "session",
        "status"
       ],
       "properties": {
        "id": {
         "type": "integer"
        },
        "name": {
         "type": "string"
        },
        "session": {
         "type": "integer",
         "nullable": true
        },
        "status": {
         "$ref": "#/components/schemas/LiveStatus",
         "nullable": true
        }
       }
      }
     }
    }
   },
   "IngestBatch": {
    "type": "object",
    "required": [
     "port",
     "seq"
    ],
    "properties": {
     "port": {
      "type": "string"
     },
     "seq": {
      "type": "integer"
     },
     "poses": {
      "type": "array",
      "items": {
       "type": "object",
       "required": [
        "t_s",
        "position_mm",
        "quaternion_wxyz"
       ],
       "properties": {
        "t_s": {
         "type": "number"
        },
        "position_mm": {
         "type": "array",
         "items": {
          "type": "number"
         }
        },
        "quaternion_wxyz": {
         "type": "array",
         "items": {
          "type": "number"
         }
        },
        "rms_px": {
         "type": "number"
        }
       }
      }
     },
     "samples": {
      "type": "array",
      "items": {
       "type": "object",
       "required": [
        "t_s",
        "confidence"
       ],
       "properties": {
        "t_s": {
         "type": "number"
        },
        "instrument": {
         "type": "string"
        },
        "insertion_mm": {
         "type": "number"
        },
        "tilt_deg": {
         "type": "number"
        },
        "roll_deg": {
         "type": "number"
        },
        "tip_mm": {
         "type": "array",
         "items": {
          "type": "number"
         }
        },
        "confidence": {
         "type": "number"
        }
       }
      }
     }
    }
   },
   "IngestAck": {
    "type": "object",
    "required": [
     "committed",
     "port",
     "seq",
     "poses",
     "samples"
    ],
    "properties": {
     "committed": {
      "type": "boolean"
     },
     "port": {
      "type": "string"
     },
     "seq": {
      "type": "integer"
     },
     "poses": {
      "type": "integer"
     },
     "samples": {
      "type": "integer"
     }
    }
   }
  }
 },
 "paths": {
  "/healthz": {
   "get": {
    "summary": "liveness; 503 while shutting down",
    "x-roles": [],
    "responses": {
     "200": {
      "description": "ok",
      "content": {
       "application/json": {
        "schema": {
         "type": "object",
         "required": [
          "status",
          "demo"
         ],
         "properties": {
          "status": {
           "type": "string"
          },
          "demo": {
           "type": "boolean",
           "description": "true when the data are simulated (serve --demo)"
          }
         }
        }
       }
      }
     },
     "503": {
      "description": "shutting down",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Error"
        }
       }
      }
     }
    },
    "security": []
   }
  },
  "/metrics": {
   "get": {
    "summary": "Prometheus text exposition",
    "x-roles": [],
    "responses": {
     "200": {
      "description": "metrics",
      "content": {
       "text/plain": {
        "schema": {
         "type": "string"
        }
       }
      }
     }
    },
    "security": []
   }
  },
  "/api/v1/rooms": {
   "get": {
    "summary": "list rooms",
    "x-roles": [
     "admin",
     "coordinator",
     "instructor",
     "trainee"
    ],
    "responses": {
     "200": {
      "description": "rooms",
      "content": {
       "application/json": {
        "schema": {
         "type": "object",
         "required": [
          "rooms"
         ],
         "properties": {
          "rooms": {
           "type": "array",
           "items": {
            "$ref": "#/components/schemas/Room"
           }
          }
         }
        }
       }
      }
     },
     "401": {
      "description": "missing, unknown or revoked token",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Error"
        }
       }
      }
     },
     "403": {
      "description": "role not allowed",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Error"
        }
       }
      }
     }
    },
    "security": [
     {
      "bearer": []
     }
    ]
   },
   "post": {
    "summary": "create a room",
    "x-roles": [
     "admin"
    ],
    "responses": {
     "201": {
      "description": "created",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Room"
        }
       }
      }
     },
     "401": {
      "description": "missing, unknown or revoked token",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Error"
        }
       }
      }
     },
     "403": {
      "description": "role not allowed",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Error"
        }
       }
      }
     },
     "400": {
      "description": "bad input (catalogue code in the body)",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Error"
        }
       }
      }
     },
     "409": {
      "description": "state conflict",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Error"
        }
       }
      }
     },
     "413": {
      "description": "body over the limit",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Error"
        }
       }
      }
     },
     "415": {
      "description": "not JSON",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Error"
        }
       }
      }
     }
    },
    "security": [
     {
      "bearer": []
     }
    ],
    "requestBody": {
     "required": true,
     "content": {
      "application/json": {
       "schema": {
        "type": "object",
        "required": [
         "name"
        ],
        "properties": {
         "name": {
          "type": "string"
         }
        }
       }
      }
     }
    }
   }
  },
  "/api/v1/rooms/{id}": {
   "get": {
    "summary": "one room",
    "x-roles": [
     "admin",
     "coordinator",
     "instructor",
     "trainee"
    ],
    "responses": {
     "200": {
      "description": "room",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Room"
        }
       }
      }
     },
     "401": {
      "description": "missing, unknown or revoked token",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Error"
        }
       }
      }
     },
     "403": {
      "description": "role not allowed",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Error"
        }
       }
      }
     },
     "404": {
      "description": "no such resource",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Error"
        }
       }
      }
     }
    },
    "security": [
     {
      "bearer": []
     }
    ],
    "parameters": [
     {
      "name": "id",
      "in": "path",
      "required": true,
      "schema": {
       "type": "integer"
      }
     }
    ]
   }
  },
  "/api/v1/rooms/{id}/ports": {
   "get": {
    "summary": "ports of a room",
    "x-roles": [
     "admin",
     "coordinator",
     "instructor",
     "trainee"
    ],
    "responses": {
     "200": {
      "description": "ports",
      "content": {
       "application/json": {
        "schema": {
         "type": "object",
         "required": [
          "ports"
         ],
         "properties": {
          "ports": {
           "type": "array",
           "items": {
            "$ref": "#/components/schemas/Port"
           }
          }
         }
        }
       }
      }
     },
     "401": {
      "description": "missing, unknown or revoked token",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Error"
        }
       }
      }
     },
     "403": {
      "description": "role not allowed",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Error"
        }
       }
      }
     },
     "404": {
      "description": "no such resource",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Error"
        }
       }
      }
     }
    },
    "security": [
     {
      "bearer": []
     }
    ],
    "parameters": [
     {
      "name": "id",
      "in": "path",
      "required": true,
      "schema": {
       "type": "integer"
      }
     }
    ]
   },
   "post": {
    "summary": "add a port with its rig.json",
    "x-roles": [
     "admin"
    ],
    "responses": {
     "201": {
      "description": "created",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Port"
        }
       }
      }
     },
     "401": {
      "description": "missing, unknown or revoked token",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Error"
        }
       }
      }
     },
     "403": {
      "description": "role not allowed",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Error"
        }
       }
      }
     },
     "400": {
      "description": "bad input (catalogue code in the body)",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Error"
        }
       }
      }
     },
     "404": {
      "description": "no such resource",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Error"
        }
       }
      }
     },
     "409": {
      "description": "state conflict",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Error"
        }
       }
      }
     }
    },
    "security": [
     {
      "bearer": []
     }
    ],
    "requestBody": {
     "required": true,
     "content": {
      "application/json": {
       "schema": {
        "type": "object",
        "required": [
         "name"
        ],
        "properties": {
         "name": {
          "type": "string"
         },
         "rig": {
          "type": "object"
         }
        }
       }
      }
     }
    },
    "parameters": [
     {
      "name": "id",
      "in": "path",
      "required": true,
      "schema": {
       "type": "integer"
      }
     }
    ]
   }
  },
  "/api/v1/instruments": {
   "get": {
    "summary": "the instrument catalog",
    "x-roles": [
     "admin",
     "coordinator",
     "instructor",
     "trainee"
    ],
    "responses": {
     "200": {
      "description": "instruments",
      "content": {
       "application/json": {
        "schema": {
         "type": "object",
         "required": [
          "instruments"
         ],
         "properties": {
          "instruments": {
           "type": "array",
           "items": {
            "$ref": "#/components/schemas/Instrument"
           }
          }
         }
        }
       }
      }
     },
     "401": {
      "description": "missing, unknown or revoked token",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Error"
        }
       }
      }
     },
     "403": {
      "description": "role not allowed",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Error"
        }
       }
      }
     }
    },
    "security": [
     {
      "bearer": []
     }
    ]
   },
   "post": {
    "summary": "add or update an instrument (by code)",
    "x-roles": [
     "admin"
    ],
    "responses": {
     "201": {
      "description": "stored",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Instrument"
        }
       }
      }
     },
     "401": {
      "description": "missing, unknown or revoked token",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Error"
        }
       }
      }
     },
     "403": {
      "description": "role not allowed",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Error"
        }
       }
      }
     },
     "400": {
      "description": "bad input (catalogue code in the body)",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Error"
        }
       }
      }
     }
    },
    "security": [
     {
      "bearer": []
     }
    ],
    "requestBody": {
     "required": true,
     "content": {
      "application/json": {
       "schema": {
        "type": "object",
        "required": [
         "code",
         "name",
         "type",
         "marker_radius_mm",
         "marker_to_tip_mm",
         "shaft_diameter_mm"
        ],
        "properties": {
         "code": {
          "type": "array",
          "items": {
           "type": "string"
          }
         },
         "name": {
          "type": "string"
         },
         "type": {
          "type": "string"
         },
         "marker_radius_mm": {
          "type": "number"
         },
         "marker_to_tip_mm": {
          "type": "number"
         },
         "shaft_diameter_mm": {
          "type": "number"
         }
        }
       }
      }
     }
    }
   }
  },
  "/api/v1/procedure-types": {
   "get": {
    "summary": "procedure types",
    "x-roles": [
     "admin",
     "coordinator",
     "instructor",
     "trainee"
    ],
    "responses": {
     "200": {
      "description": "types",
      "content": {
       "application/json": {
        "schema": {
         "type": "object",
         "required": [
          "procedure_types"
         ],
         "properties": {
          "procedure_types": {
           "type": "array",
           "items": {
            "$ref": "#/components/schemas/ProcedureType"
           }
          }
         }
        }
       }
      }
     },
     "401": {
      "description": "missing, unknown or revoked token",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Error"
        }
       }
      }
     },
     "403": {
      "description": "role not allowed",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Error"
        }
       }
      }
     }
    },
    "security": [
     {
      "bearer": []
     }
    ]
   },
   "post": {
    "summary": "add a procedure type",
    "x-roles": [
     "admin"
    ],
    "responses": {
     "201": {
      "description": "created",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/ProcedureType"
        }
       }
      }
     },
     "401": {
      "description": "missing, unknown or revoked token",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Error"
        }
       }
      }
     },
     "403": {
      "description": "role not allowed",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Error"
        }
       }
      }
     },
     "400": {
      "description": "bad input (catalogue code in the body)",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Error"
        }
       }
      }
     },
     "409": {
      "description": "state conflict",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Error"
        }
       }
      }
     }
    },
    "security": [
     {
      "bearer": []
     }
    ],
    "requestBody": {
     "required": true,
     "content": {
      "application/json": {
       "schema": {
        "type": "object",
        "required": [
         "name",
         "expected_duration_s"
        ],
        "properties": {
         "name": {
          "type": "string"
         },
         "expected_duration_s": {
          "type": "number"
         }
        }
       }
      }
     }
    }
   }
  },
  "/api/v1/trainees": {
   "get": {
    "summary": "trainees",
    "x-roles": [
     "admin",
     "instructor"
    ],
    "responses": {
     "200": {
      "description": "trainees",
      "content": {
       "application/json": {
        "schema": {
         "type": "object",
         "required": [
          "trainees"
         ],
         "properties": {
          "trainees": {
           "type": "array",
           "items": {
            "$ref": "#/components/schemas/Trainee"
           }
          }
         }
        }
       }
      }
     },
     "401": {
      "description": "missing, unknown or revoked token",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Error"
        }
       }
      }
     },
     "403": {
      "description": "role not allowed",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Error"
        }
       }
      }
     }
    },
    "security": [
     {
      "bearer": []
     }
    ]
   },
   "post": {
    "summary": "add a trainee",
    "x-roles": [
     "admin",
     "instructor"
    ],
    "responses": {
     "201": {
      "description": "created",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Trainee"
        }
       }
      }
     },
     "401": {
      "description": "missing, unknown or revoked token",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Error"
        }
       }
      }
     },
     "403": {
      "description": "role not allowed",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Error"
        }
       }
      }
     },
     "400": {
      "description": "bad input (catalogue code in the body)",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Error"
        }
       }
      }
     }
    },
    "security": [
     {
      "bearer": []
     }
    ],
    "requestBody": {
     "required": true,
     "content": {
      "application/json": {
       "schema": {
        "type": "object",
        "required": [
         "name"
        ],
        "properties": {
         "name": {
          "type": "string"
         },
         "level": {
          "type": "string"
         }
        }
       }
      }
     }
    }
   }
  },
  "/api/v1/trainees/{id}": {
   "get": {
    "summary": "one trainee (a trainee token: itself only)",
    "x-roles": [
     "admin",
     "instructor",
     "trainee"
    ],
    "responses": {
     "200": {
      "description": "trainee",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Trainee"
        }
       }
      }
     },
     "401": {
      "description": "missing, unknown or revoked token",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Error"
        }
       }
      }
     },
     "403": {
      "description": "role not allowed",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Error"
        }
       }
      }
     },
     "404": {
      "description": "no such resource",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Error"
        }
       }
      }
     }
    },
    "security": [
     {
      "bearer": []
     }
    ],
    "parameters": [
     {
      "name": "id",
      "in": "path",
      "required": true,
      "schema": {
       "type": "integer"
      }
     }
    ]
   }
  },
  "/api/v1/trainees/{id}/progress": {
   "get": {
    "summary": "scores over a trainee's stopped sessions",
    "x-roles": [
     "admin",
     "instructor",
     "trainee"
    ],
    "responses": {
     "200": {
      "description": "progress",
      "content": {
       "application/json": {
        "schema": {
         "type": "object",
         "required": [
          "trainee",
          "sessions"
         ],
         "properties": {
          "trainee": {
           "type": "integer"
          },
          "sessions": {
           "type": "array",
           "items": {
            "type": "object",
            "required": [
             "session",
             "task",
             "stopped_at",
             "score"
            ],
            "properties": {
             "session": {
              "type": "integer"
             },
             "task": {
              "type": "string",
              "nullable": true
             },
             "stopped_at": {
              "type": "string"
             },
             "score": {
              "type": "number",
              "nullable": true
             }
            }
           }
          }
         }
        }
       }
      }
     },
     "401": {
      "description": "missing, unknown or revoked token",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Error"
        }
       }
      }
     },
     "403": {
      "description": "role not allowed",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Error"
        }
       }
      }
     },
     "404": {
      "description": "no such resource",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Error"
        }
       }
      }
     }
    },
    "security": [
     {
      "bearer": []
     }
    ],
    "parameters": [
     {
      "name": "id",
      "in": "path",
      "required": true,
      "schema": {
       "type": "integer"
      }
     }
    ]
   }
  },
  "/api/v1/sessions": {
   "post": {
    "summary": "create a procedure or training session",
    "x-roles": [
     "admin",
     "coordinator",
     "instructor"
    ],
    "responses": {
     "201": {
      "description": "created",
      "content": {
       "application/json": {
        "schema": {
         "type": "object",
         "required": [
          "id"
         ],
         "properties": {
          "id": {
           "type": "integer"
          }
         }
        }
       }
      }
     },
     "401": {
      "description": "missing, unknown or revoked token",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Error"
        }
       }
      }
     },
     "403": {
      "description": "role not allowed",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Error"
        }
       }
      }
     },
     "400": {
      "description": "bad input (catalogue code in the body)",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Error"
        }
       }
      }
     },
     "413": {
      "description": "body over the limit",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Error"
        }
       }
      }
     },
     "415": {
      "description": "not JSON",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Error"
        }
       }
      }
     },
     "422": {
      "description": "unknown reference",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Error"
        }
       }
      }
     }
    },
    "security": [
     {
      "bearer": []
     }
    ],
    "requestBody": {
     "required": true,
     "content": {
      "application/json": {
       "schema": {
        "type": "object",
        "required": [
         "kind",
         "room"
        ],
        "properties": {
         "kind": {
          "type": "string"
         },
         "room": {
          "type": "integer"
         },
         "procedure_type": {
          "type": "integer"
         },
         "task": {
          "type": "string"
         },
         "trainee": {
          "type": "integer"
         }
        }
       }
      }
     }
    }
   },
   "get": {
    "summary": "sessions with filters, keyset paging by id",
    "x-roles": [
     "admin",
     "coordinator",
     "instructor",
     "trainee"
    ],
    "responses": {
     "200": {
      "description": "page",
      "content": {
       "application/json": {
        "schema": {
         "type": "object",
         "required": [
          "sessions",
          "next_after"
         ],
         "properties": {
          "sessions": {
           "type": "array",
           "items": {
            "$ref": "#/components/schemas/Session"
           }
          },
          "next_after": {
           "type": "integer",
           "nullable": true
          }
         }
        }
       }
      }
     },
     "401": {
      "description": "missing, unknown or revoked token",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Error"
        }
       }
      }
     },
     "403": {
      "description": "role not allowed",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Error"
        }
       }
      }
     },
     "400": {
      "description": "bad input (catalogue code in the body)",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Error"
        }
       }
      }
     }
    },
    "security": [
     {
      "bearer": []
     }
    ],
    "parameters": [
     {
      "name": "room",
      "in": "query",
      "required": false,
      "schema": {
       "type": "integer"
      },
      "description": "room id"
     },
     {
      "name": "trainee",
      "in": "query",
      "required": false,
      "schema": {
       "type": "integer"
      },
      "description": "trainee id"
     },
     {
      "name": "kind",
      "in": "query",
      "required": false,
      "schema": {
       "type": "string"
      },
      "description": "procedure|training"
     },
     {
      "name": "state",
      "in": "query",
      "required": false,
      "schema": {
       "type": "string"
      },
      "description": "created|running|stopped"
     },
     {
      "name": "after",
      "in": "query",
      "required": false,
      "schema": {
       "type": "integer"
      },
      "description": "ids greater than this"
     },
     {
      "name": "limit",
      "in": "query",
      "required": false,
      "schema": {
       "type": "integer"
      },
      "description": "page size 1..1000"
     }
    ]
   }
  },
  "/api/v1/sessions/{id}": {
   "get": {
    "summary": "one session",
    "x-roles": [
     "admin",
     "coordinator",
     "instructor",
     "trainee"
    ],
    "responses": {
     "200": {
      "description": "session",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Session"
        }
       }
      }
     },
     "401": {
      "description": "missing, unknown or revoked token",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Error"
        }
       }
      }
     },
     "403": {
      "description": "role not allowed",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Error"
        }
       }
      }
     },
     "404": {
      "description": "no such resource",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Error"
        }
       }
      }
     }
    },
    "security": [
     {
      "bearer": []
     }
    ],
    "parameters": [
     {
      "name": "id",
      "in": "path",
      "required": true,
      "schema": {
       "type": "integer"
      }
     }
    ]
   }
  },
  "/api/v1/sessions/{id}/start": {
   "post": {
    "summary": "created -> running",
    "x-roles": [
     "admin",
     "coordinator",
     "instructor"
    ],
    "responses": {
     "200": {
      "description": "running",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Session"
        }
       }
      }
     },
     "401": {
      "description": "missing, unknown or revoked token",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Error"
        }
       }
      }
     },
     "403": {
      "description": "role not allowed",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Error"
        }
       }
      }
     },
     "404": {
      "description": "no such resource",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Error"
        }
       }
      }
     },
     "409": {
      "description": "state conflict",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Error"
        }
       }
      }
     }
    },
    "security": [
     {
      "bearer": []
     }
    ],
    "parameters": [
     {
      "name": "id",
      "in": "path",
      "required": true,
      "schema": {
       "type": "integer"
      }
     }
    ]
   }
  },
  "/api/v1/sessions/{id}/stop": {
   "post": {
    "summary": "running -> stopped; computes and stores metrics, score, timeline",
    "x-roles": [
     "admin",
     "coordinator",
     "instructor"
    ],
    "responses": {
     "200": {
      "description": "stopped",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Session"
        }
       }
      }
     },
     "401": {
      "description": "missing, unknown or revoked token",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Error"
        }
       }
      }
     },
     "403": {
      "description": "role not allowed",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Error"
        }
       }
      }
     },
     "404": {
      "description": "no such resource",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Error"
        }
       }
      }
     },
     "409": {
      "description": "state conflict",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Error"
        }
       }
      }
     }
    },
    "security": [
     {
      "bearer": []
     }
    ],
    "parameters": [
     {
      "name": "id",
      "in": "path",
      "required": true,
      "schema": {
       "type": "integer"
      }
     }
    ]
   }
  },
  "/api/v1/sessions/{id}/samples": {
   "post": {
    "summary": "an edge device's batch; idempotent by (session, port, seq); 200 only once committed",
    "x-roles": [
     "admin",
     "device"
    ],
    "responses": {
     "200": {
      "description": "committed",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/IngestAck"
        }
       }
      }
     },
     "401": {
      "description": "missing, unknown or revoked token",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Error"
        }
       }
      }
     },
     "403": {
      "description": "role not allowed",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Error"
        }
       }
      }
     },
     "400": {
      "description": "bad input (catalogue code in the body)",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Error"
        }
       }
      }
     },
     "404": {
      "description": "no such resource",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Error"
        }
       }
      }
     },
     "409": {
      "description": "state conflict",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Error"
        }
       }
      }
     },
     "413": {
      "description": "body over the limit",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Error"
        }
       }
      }
     },
     "415": {
      "description": "not JSON",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Error"
        }
       }
      }
     },
     "503": {
      "description": "shutting down",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Error"
        }
       }
      }
     }
    },
    "security": [
     {
      "bearer": []
     }
    ],
    "requestBody": {
     "required": true,
     "content": {
      "application/json": {
       "schema": {
        "$ref": "#/components/schemas/IngestBatch"
       }
      }
     }
    },
    "parameters": [
     {
      "name": "id",
      "in": "path",
      "required": true,
      "schema": {
       "type": "integer"
      }
     }
    ]
   }
  },
  "/api/v1/sessions/{id}/metrics": {
   "get": {
    "summary": "dexterity metrics of a stopped session",
    "x-roles": [
     "admin",
     "coordinator",
     "instructor",
     "trainee"
    ],
    "responses": {
     "200": {
      "description": "metrics",
      "content": {
       "application/json": {
        "schema": {
         "type": "object",
         "required": [
          "session",
          "metrics",
          "computed_at"
         ],
         "properties": {
          "session": {
           "type": "integer"
          },
          "metrics": {
           "type": "object"
          },
          "computed_at": {
           "type": "string"
          }
         }
        }
       }
      }
     },
     "401": {
      "description": "missing, unknown or revoked token",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Error"
        }
       }
      }
     },
     "403": {
      "description": "role not allowed",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Error"
        }
       }
      }
     },
     "404": {
      "description": "no such resource",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Error"
        }
       }
      }
     },
     "409": {
      "description": "state conflict",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Error"
        }
       }
      }
     }
    },
    "security": [
     {
      "bearer": []
     }
    ],
    "parameters": [
     {
      "name": "id",
      "in": "path",
      "required": true,
      "schema": {
       "type": "integer"
      }
     }
    ]
   }
  },
  "/api/v1/sessions/{id}/score": {
   "get": {
    "summary": "skill score of a stopped session",
    "x-roles": [
     "admin",
     "coordinator",
     "instructor",
     "trainee"
    ],
    "responses": {
     "200": {
      "description": "score",
      "content": {
       "application/json": {
        "schema": {
         "type": "object",
         "required": [
          "session",
          "score",
          "detail",
          "computed_at"
         ],
         "properties": {
          "session": {
           "type": "integer"
          },
          "score": {
           "type": "number",
           "nullable": true
          },
          "detail": {
           "type": "object"
          },
          "computed_at": {
           "type": "string"
          }
         }
        }
       }
      }
     },
     "401": {
      "description": "missing, unknown or revoked token",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Error"
        }
       }
      }
     },
     "403": {
      "description": "role not allowed",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Error"
        }
       }
      }
     },
     "404": {
      "description": "no such resource",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Error"
        }
       }
      }
     },
     "409": {
      "description": "state conflict",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Error"
        }
       }
      }
     }
    },
    "security": [
     {
      "bearer": []
     }
    ],
    "parameters": [
     {
      "name": "id",
      "in": "path",
      "required": true,
      "schema": {
       "type": "integer"
      }
     }
    ]
   }
  },
  "/api/v1/sessions/{id}/trajectory": {
   "get": {
    "summary": "instrument samples, uniformly decimated to max_points",
    "x-roles": [
     "admin",
     "coordinator",
     "instructor",
     "trainee"
    ],
    "responses": {
     "200": {
      "description": "trajectory",
      "content": {
       "application/json": {
        "schema": {
         "type": "object",
         "required": [
          "session",
          "total",
          "stride",
          "points"
         ],
         "properties": {
          "session": {
           "type": "integer"
          },
          "total": {
           "type": "integer"
          },
          "stride": {
           "type": "integer"
          },
          "points": {
           "type": "array",
           "items": {
            "type": "object",
            "required": [
             "t_s",
             "port",
             "instrument",
             "insertion_mm",
             "tip_mm"
            ],
            "properties": {
             "t_s": {
              "type": "number"
             },
             "port": {
              "type": "string"
             },
             "instrument": {
              "type": "string"
             },
             "insertion_mm": {
              "type": "number",
              "nullable": true
             },
             "tip_mm": {
              "type": "array",
              "items": {
               "type": "number"
              },
              "nullable": true
             }
            }
           }
          }
         }
        }
       }
      }
     },
     "401": {
      "description": "missing, unknown or revoked token",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Error"
        }
       }
      }
     },
     "403": {
      "description": "role not allowed",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Error"
        }
       }
      }
     },
     "400": {
      "description": "bad input (catalogue code in the body)",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Error"
        }
       }
      }
     },
     "404": {
      "description": "no such resource",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Error"
        }
       }
      }
     }
    },
    "security": [
     {
      "bearer": []
     }
    ],
    "parameters": [
     {
      "name": "id",
      "in": "path",
      "required": true,
      "schema": {
       "type": "integer"
      }
     },
     {
      "name": "port",
      "in": "query",
      "required": false,
      "schema": {
       "type": "string"
      },
      "description": "only this port"
     },
     {
      "name": "max_points",
      "in": "query",
      "required": false,
      "schema": {
       "type": "integer"
      },
      "description": "2..100000, default 2000"
     }
    ]
   }
  },
  "/api/v1/sessions/{id}/events": {
   "get": {
    "summary": "timeline events and alerts",
    "x-roles": [
     "admin",
     "coordinator",
     "instructor",
     "trainee"
    ],
    "responses": {
     "200": {
      "description": "events",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Events"
        }
       }
      }
     },
     "401": {
      "description": "missing, unknown or revoked token",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Error"
        }
       }
      }
     },
     "403": {
      "description": "role not allowed",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Error"
        }
       }
      }
     },
     "404": {
      "description": "no such resource",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Error"
        }
       }
      }
     }
    },
    "security": [
     {
      "bearer": []
     }
    ],
    "parameters": [
     {
      "name": "id",
      "in": "path",
      "required": true,
      "schema": {
       "type": "integer"
      }
     }
    ]
   }
  },
  "/api/v1/sessions/{id}/timeline": {
   "get": {
    "summary": "the timeline: stored when stopped, live while running",
    "x-roles": [
     "admin",
     "coordinator",
     "instructor",
     "trainee"
    ],
    "responses": {
     "200": {
      "description": "timeline",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Timeline"
        }
       }
      }
     },
     "401": {
      "description": "missing, unknown or revoked token",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Error"
        }
       }
      }
     },
     "403": {
      "description": "role not allowed",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Error"
        }
       }
      }
     },
     "404": {
      "description": "no such resource",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Error"
        }
       }
      }
     },
     "409": {
      "description": "state conflict",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Error"
        }
       }
      }
     }
    },
    "security": [
     {
      "bearer": []
     }
    ],
    "parameters": [
     {
      "name": "id",
      "in": "path",
      "required": true,
      "schema": {
       "type": "integer"
      }
     }
    ]
   }
  },
  "/api/v1/sessions/{id}/report": {
   "get": {
    "summary": "the session report: json (the stored results), csv (sections: session, samples as the tool CSV of DESIGN.md, metrics, score, phases, events, alerts; layout in server/report/report_csv.h), html (printable, self-contained), pdf (A4, drawn with Cairo); csv, html and pdf come as attachments (Content-Disposition)",
    "x-roles": [
     "admin",
     "coordinator",
     "instructor",
     "trainee"
    ],
    "responses": {
     "200": {
      "description": "the report in the asked format (json when format is absent)",
      "content": {
       "application/json": {
        "schema": {
         "type": "object",
         "required": [
          "session",
          "events",
          "timeline",
          "metrics",
          "score"
         ],
         "properties": {
          "session": {
           "$ref": "#/components/schemas/Session"
          },
          "events": {
           "$ref": "#/components/schemas/Events"
          },
          "timeline": {
           "$ref": "#/components/schemas/Timeline"
          },
          "metrics": {
           "type": "object",
           "nullable": true
          },
          "score": {
           "type": "object",
           "nullable": true
          }
         }
        }
       },
       "text/csv": {
        "schema": {
         "type": "string"
        }
       },
       "text/html": {
        "schema": {
         "type": "string"
        }
       },
       "application/pdf": {
        "schema": {
         "type": "string",
         "format": "binary"
        }
       }
      }
     },
     "401": {
      "description": "missing, unknown or revoked token",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Error"
        }
       }
      }
     },
     "403": {
      "description": "role not allowed",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Error"
        }
       }
      }
     },
     "400": {
      "description": "bad input (catalogue code in the body)",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Error"
        }
       }
      }
     },
     "404": {
      "description": "no such resource",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Error"
        }
       }
      }
     },
     "500": {
      "description": "the report could not be drawn",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Error"
        }
       }
      }
     }
    },
    "security": [
     {
      "bearer": []
     }
    ],
    "parameters": [
     {
      "name": "id",
      "in": "path",
      "required": true,
      "schema": {
       "type": "integer"
      }
     },
     {
      "name": "format",
      "in": "query",
      "required": false,
      "schema": {
       "type": "string",
       "enum": [
        "json",
        "csv",
        "html",
        "pdf"
       ]
      },
      "description": "json (default), csv, html or pdf; anything else is 400 bad_query"
     }
    ]
   }
  },
  "/api/v1/board": {
   "get": {
    "summary": "every room now: running session, phase, predicted end, alerts",
    "x-roles": [
     "admin",
     "coordinator"
    ],
    "responses": {
     "200": {
      "description": "board",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Board"
        }
       }
      }
     },
     "401": {
      "description": "missing, unknown or revoked token",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Error"
        }
       }
      }
     },
     "403": {
      "description": "role not allowed",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Error"
        }
       }
      }
     }
    },
    "security": [
     {
      "bearer": []
     }
    ]
   }
  },
  "/api/v1/board/events": {
   "get": {
    "summary": "Server-Sent Events for the board: snapshot, then event, alert, status, session",
    "x-roles": [
     "admin",
     "coordinator"
    ],
    "responses": {
     "200": {
      "description": "event stream",
      "content": {
       "text/event-stream": {
        "schema": {
         "type": "string"
        }
       }
      }
     },
     "401": {
      "description": "missing, unknown or revoked token",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Error"
        }
       }
      }
     },
     "403": {
      "description": "role not allowed",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Error"
        }
       }
      }
     }
    },
    "security": [
     {
      "bearer": []
     }
    ]
   }
  },
  "/api/v1/rooms/{id}/events": {
   "get": {
    "summary": "Server-Sent Events of one room",
    "x-roles": [
     "admin",
     "coordinator",
     "instructor"
    ],
    "responses": {
     "200": {
      "description": "event stream",
      "content": {
       "text/event-stream": {
        "schema": {
         "type": "string"
        }
       }
      }
     },
     "401": {
      "description": "missing, unknown or revoked token",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Error"
        }
       }
      }
     },
     "403": {
      "description": "role not allowed",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Error"
        }
       }
      }
     },
     "404": {
      "description": "no such resource",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Error"
        }
       }
      }
     }
    },
    "security": [
     {
      "bearer": []
     }
    ],
    "parameters": [
     {
      "name": "id",
      "in": "path",
      "required": true,
      "schema": {
       "type": "integer"
      }
     }
    ]
   }
  },
  "/api/v1/tokens": {
   "get": {
    "summary": "tokens (never their secrets)",
    "x-roles": [
     "admin"
    ],
    "responses": {
     "200": {
      "description": "tokens",
      "content": {
       "application/json": {
        "schema": {
         "type": "object",
         "required": [
          "tokens"
         ],
         "properties": {
          "tokens": {
           "type": "array",
           "items": {
            "$ref": "#/components/schemas/Token"
           }
          }
         }
        }
       }
      }
     },
     "401": {
      "description": "missing, unknown or revoked token",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Error"
        }
       }
      }
     },
     "403": {
      "description": "role not allowed",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Error"
        }
       }
      }
     }
    },
    "security": [
     {
      "bearer": []
     }
    ]
   },
   "post": {
    "summary": "create a token; its secret is in this answer only",
    "x-roles": [
     "admin"
    ],
    "responses": {
     "201": {
      "description": "created",
      "content": {
       "application/json": {
        "schema": {
         "type": "object",
         "required": [
          "id",
          "role",
          "token"
         ],
         "properties": {
          "id": {
           "type": "integer"
          },
          "role": {
           "type": "string"
          },
          "token": {
           "type": "string"
          }
         }
        }
       }
      }
     },
     "401": {
      "description": "missing, unknown or revoked token",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Error"
        }
       }
      }
     },
     "403": {
      "description": "role not allowed",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Error"
        }
       }
      }
     },
     "400": {
      "description": "bad input (catalogue code in the body)",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Error"
        }
       }
      }
     },
     "422": {
      "description": "unknown reference",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Error"
        }
       }
      }
     }
    },
    "security": [
     {
      "bearer": []
     }
    ],
    "requestBody": {
     "required": true,
     "content": {
      "application/json": {
       "schema": {
        "type": "object",
        "required": [
         "role"
        ],
        "properties": {
         "role": {
          "type": "string"
         },
         "trainee": {
          "type": "integer"
         },
         "label": {
          "type": "string"
         }
        }
       }
      }
     }
    }
   }
  },
  "/api/v1/tokens/{id}": {
   "delete": {
    "summary": "revoke a token",
    "x-roles": [
     "admin"
    ],
    "responses": {
     "200": {
      "description": "revoked",
      "content": {
       "application/json": {
        "schema": {
         "type": "object",
         "required": [
          "id",
          "revoked"
         ],
         "properties": {
          "id": {
           "type": "integer"
          },
          "revoked": {
           "type": "boolean"
          }
         }
        }
       }
      }
     },
     "401": {
      "description": "missing, unknown or revoked token",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Error"
        }
       }
      }
     },
     "403": {
      "description": "role not allowed",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Error"
        }
       }
      }
     },
     "404": {
      "description": "no such resource",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Error"
        }
       }
      }
     }
    },
    "security": [
     {
      "bearer": []
     }
    ],
    "parameters": [
     {
      "name": "id",
      "in": "path",
      "required": true,
      "schema": {
       "type": "integer"
      }
     }
    ]
   }
  },
  "/api/v1/audit": {
   "get": {
    "summary": "the audit log of accepted writes",
    "x-roles": [
     "admin"
    ],
    "responses": {
     "200": {
      "description": "entries",
      "content": {
       "application/json": {
        "schema": {
         "type": "object",
         "required": [
          "entries"
         ],
         "properties": {
          "entries": {
           "type": "array",
           "items": {
            "$ref": "#/components/schemas/AuditEntry"
           }
          }
         }
        }
       }
      }
     },
     "401": {
      "description": "missing, unknown or revoked token",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Error"
        }
       }
      }
     },
     "403": {
      "description": "role not allowed",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Error"
        }
       }
      }
     },
     "400": {
      "description": "bad input (catalogue code in the body)",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Error"
        }
       }
      }
     }
    },
    "security": [
     {
      "bearer": []
     }
    ],
    "parameters": [
     {
      "name": "after",
      "in": "query",
      "required": false,
      "schema": {
       "type": "integer"
      },
      "description": "ids greater than this"
     },
     {
      "name": "limit",
      "in": "query",
      "required": false,
      "schema": {
       "type": "integer"
      },
      "description": "1..1000"
     }
    ]
   }
  },
  "/api/v1/jobs": {
   "get": {
    "summary": "upload jobs",
    "x-roles": [
     "admin",
     "coordinator",
     "instructor"
    ],
    "responses": {
     "200": {
      "description": "jobs",
      "content": {
       "application/json": {
        "schema": {
         "type": "object",
         "required": [
          "jobs"
         ],
         "properties": {
          "jobs": {
           "type": "array",
           "items": {
            "$ref": "#/components/schemas/Job"
           }
          }
         }
        }
       }
      }
     },
     "401": {
      "description": "missing, unknown or revoked token",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Error"
        }
       }
      }
     },
     "403": {
      "description": "role not allowed",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Error"
        }
       }
      }
     }
    },
    "security": [
     {
      "bearer": []
     }
    ]
   },
   "post": {
    "summary": "upload a recorded video of one port (raw body) into a running session",
    "x-roles": [
     "admin",
     "coordinator",
     "instructor"
    ],
    "responses": {
     "202": {
      "description": "accepted",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Job"
        }
       }
      }
     },
     "401": {
      "description": "missing, unknown or revoked token",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Error"
        }
       }
      }
     },
     "403": {
      "description": "role not allowed",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Error"
        }
       }
      }
     },
     "400": {
      "description": "bad input (catalogue code in the body)",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Error"
        }
       }
      }
     },
     "409": {
      "description": "state conflict",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Error"
        }
       }
      }
     },
     "413": {
      "description": "body over the limit",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Error"
        }
       }
      }
     },
     "422": {
      "description": "unknown reference",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Error"
        }
       }
      }
     },
     "501": {
      "description": "not available in this build",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Error"
        }
       }
      }
     }
    },
    "security": [
     {
      "bearer": []
     }
    ],
    "parameters": [
     {
      "name": "session",
      "in": "query",
      "required": false,
      "schema": {
       "type": "integer"
      },
      "description": "running session id"
     },
     {
      "name": "port",
      "in": "query",
      "required": false,
      "schema": {
       "type": "string"
      },
      "description": "port name"
     }
    ]
   }
  },
  "/api/v1/jobs/{id}": {
   "get": {
    "summary": "one job with progress",
    "x-roles": [
     "admin",
     "coordinator",
     "instructor"
    ],
    "responses": {
     "200": {
      "description": "job",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Job"
        }
       }
      }
     },
     "401": {
      "description": "missing, unknown or revoked token",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Error"
        }
       }
      }
     },
     "403": {
      "description": "role not allowed",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Error"
        }
       }
      }
     },
     "404": {
      "description": "no such resource",
      "content": {
       "application/json": {
        "schema": {
         "$ref": "#/components/schemas/Error"
        }
       }
      }
     }
    },
    "security": [
     {
      "bearer": []
     }
    ],
    "parameters": [
     {
      "name": "id",
      "in": "path",
      "required": true,
      "schema": {
       "type": "integer"
      }
     }
    ]
   }
  }
 }
}
